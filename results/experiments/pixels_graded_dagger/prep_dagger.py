"""Copy a clone run and give its config a DAgger entry, so train.py --resume runs the round on that clone."""
import shutil, sys, yaml
from pathlib import Path
src, dst = Path(sys.argv[1]), Path(sys.argv[2])
shutil.copytree(src, dst, ignore=shutil.ignore_patterns("*.pkl", "tb"))
cfg = yaml.safe_load((dst / "config.yml").read_text())
cfg["hyperparams"]["dagger"] = {"rounds": 1, "episodes": 100, "epochs": 4, "refit": "continue",
                                "learning_rate": 0.0003, "takeover_after": 150, "seed": 500000,
                                "env_kwargs": {"blocks_per_episode": 1, "start_layers": "random", "start_held": 0.0}}
(dst / "config.yml").write_text(yaml.safe_dump(cfg, sort_keys=False))
