"""papilio.simulate."""
