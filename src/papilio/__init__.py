"""papilio: flapping flight of butterflies and robotic butterfly flyers.

The curated public API lives here; submodules hold the details.
"""

from papilio.errors import ConfigError, DivergenceError, PapilioError

__version__ = "0.1.0"

__all__ = ["ConfigError", "DivergenceError", "PapilioError", "__version__"]
