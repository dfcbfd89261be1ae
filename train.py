#!/usr/bin/env python
"""Train a Stable-Baselines3 agent on JengaTower-v0: ``python train.py --algo sac``.

See ``python train.py --help`` and ``agents/training.py``.
"""

import sys

from agents.training import main

if __name__ == "__main__":
    sys.exit(main())
