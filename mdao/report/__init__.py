"""Reports: tables and plots of study results."""
