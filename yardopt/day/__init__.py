"""A terminal's day as it unfolds: events, re-planning from where it stands, and
simulated days."""
