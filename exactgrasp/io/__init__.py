"""Input/output: JSON reports in the tool-wide number convention, certificates."""
