import yaml

from swarmmap.config import validate
from swarmmap.errors import SwarmmapError

try:
    config.update(validate(config))
except SwarmmapError as exc:
    raise SystemExit(f"config error: {exc}")

PROFILE = config["profile"]
RESULTS = f"results/{PROFILE}"


def resolved_config_path():
    return f"{RESULTS}/config.resolved.yaml"


rule resolved_config:
    output:
        resolved_config_path(),
    log:
        f"{RESULTS}/logs/resolved_config.log",
    run:
        with open(output[0], "w") as fh:
            yaml.safe_dump(dict(config), fh, sort_keys=True)
