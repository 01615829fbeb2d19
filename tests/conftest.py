import os
import tempfile

# every test session compiles into its own cache folder, so "cache hit" tests start cold
os.environ.setdefault("ACAUSAL_CACHE_DIR", tempfile.mkdtemp(prefix="acausal-cache-"))
