"""Reports rendered from the ledger: the audit report (JSON, HTML, PDF, plots) and exports."""
