"""The episode as an event-sourced state machine: events, state fold, decide, replay."""
