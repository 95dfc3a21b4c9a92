"""papilio.io."""
