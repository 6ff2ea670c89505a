"""Bad-input suites: schemathesis over the served API, hypothesis over the validators."""
