"""An Optuna study as a shared work queue (``queue``) over a storage several processes or machines
can open (``storage``); ``tune`` and ``compare --storage`` both run on it."""
