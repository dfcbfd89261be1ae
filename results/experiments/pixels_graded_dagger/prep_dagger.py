"""Copy a clone's run folder and give its config a DAgger entry, so that ``train.py --resume`` runs the round
on that clone (the round's settings below).

usage: python prep_dagger.py CLONE_RUN_FOLDER NEW_RUN_FOLDER
"""

import shutil
import sys
from pathlib import Path

import yaml

DAGGER = {"rounds": 1, "episodes": 100, "epochs": 4, "refit": "continue", "learning_rate": 0.0003,
          "takeover_after": 150, "seed": 500000,
          "env_kwargs": {"blocks_per_episode": 1, "start_layers": "random", "start_held": 0.0}}


def main(source: str, destination: str) -> None:
    src, dst = Path(source), Path(destination)
    shutil.copytree(src, dst, ignore=shutil.ignore_patterns("*.pkl", "tb"))
    config = yaml.safe_load((dst / "config.yml").read_text())
    config["hyperparams"]["dagger"] = DAGGER
    (dst / "config.yml").write_text(yaml.safe_dump(config, sort_keys=False))


if __name__ == "__main__":
    main(*sys.argv[1:3])
