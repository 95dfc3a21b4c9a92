"""papilio.viz."""
