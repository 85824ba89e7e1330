"""`python -m studies` runs the `gyrostab` command line."""
import sys

from studies.cli import main

sys.exit(main())
