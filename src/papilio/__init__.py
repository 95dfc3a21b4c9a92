"""papilio: flapping flight of butterflies and robotic butterfly flyers.

The curated public API lives here; submodules hold the details.
"""

# before any import that may load libgomp (Pinocchio does): its idle threads then sleep
from papilio.threads import sleep_idle_openmp_threads

#: Whether ``import papilio`` set ``OMP_WAIT_POLICY=PASSIVE`` (False: the user's setting kept).
PASSIVE_OPENMP_THREADS = sleep_idle_openmp_threads()

from papilio.errors import ConfigError, DivergenceError, PapilioError  # noqa: E402

__version__ = "0.1.0"

__all__ = ["ConfigError", "DivergenceError", "PapilioError", "__version__"]
