import sys

from ekfteach.tools.cli import main

sys.exit(main())
