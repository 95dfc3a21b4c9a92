"""papilio.control."""
