"""The headline experiment (`frame bench full-system`): manifests, runner, scoring, report."""
