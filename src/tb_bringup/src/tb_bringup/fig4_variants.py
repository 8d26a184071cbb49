"""Fig. 4's protocols: named variants over the training config and the simulator's noise (config/fig4_variants.yaml).

Every variant is checked when the file is loaded, each through the same TrainConfig a run builds, so a bad field
in any of them is one ConfigError naming the file, the variant and the field before a single episode is played.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from tb_common.config import ConfigError, merge, read_yaml
from tb_common.paths import share
from tb_dql_agent.config import TrainConfig, default_config_path, load_config
from tb_stage_sim.config import SimConfig, noise_profile, noise_profiles

# What the runner sets for each run; a variant may not
RUNNER_FIELDS = {"run": ("seed", "episodes"), "exploration": ("method",)}


@dataclass(frozen=True)
class Variant:
    name: str
    description: str
    noise: str
    train: dict = field(default_factory=dict)  # overrides merged over the training config

    def config(self, base: str | Path, overrides: dict | None = None) -> TrainConfig:
        return load_config(base, merge(self.train, overrides))

    def sim_config(self) -> SimConfig:
        return noise_profile(self.noise)


@dataclass(frozen=True)
class Variants:
    path: Path
    default: str
    variants: dict[str, Variant]

    def get(self, name: str) -> Variant:
        if name not in self.variants:
            raise ConfigError(f"{self.path}: unknown variant {name!r}; valid: {', '.join(self.variants)}")
        return self.variants[name]

    def listing(self) -> str:
        width = max(len(n) for n in self.variants)
        lines = [
            f"{name:<{width}}  noise={v.noise:<7} {v.description}" + ("  [default]" if name == self.default else "")
            for name, v in self.variants.items()
        ]
        return "\n".join(lines)


def default_variants_path() -> Path:
    return share("tb_bringup", "config", "fig4_variants.yaml")


def _mapping(value: object, where: str) -> dict:
    if value is None:
        return {}
    if not isinstance(value, dict):
        raise ConfigError(f"{where}: expected a mapping, got {value!r}")
    return value


def load_variants(path: str | Path | None = None, base_config: str | Path | None = None) -> Variants:
    """The variants file, every variant checked against `base_config` (default: tb_dql_agent's train.yaml)."""
    path = Path(path) if path is not None else default_variants_path()
    base = base_config if base_config is not None else default_config_path()
    data = _mapping(read_yaml(path), str(path))
    unknown = sorted(set(data) - {"default", "common", "variants"})
    if unknown:
        raise ConfigError(f"{path}: unknown key(s) {unknown}; allowed: ['common', 'default', 'variants']")
    common = _mapping(data.get("common"), f"{path}: common")
    raw = _mapping(data.get("variants"), f"{path}: variants")
    if not raw:
        raise ConfigError(f"{path}: variants: expected at least one variant")
    variants = {}
    for name, spec in raw.items():
        where = f"{path}: variant '{name}'"
        spec = _mapping(spec, where)
        extra = sorted(set(spec) - {"description", "noise", "train"})
        if extra:
            raise ConfigError(f"{where}: unknown key(s) {extra}; allowed: ['description', 'noise', 'train']")
        noise = spec.get("noise", "gazebo")
        if noise not in noise_profiles():
            raise ConfigError(f"{where}: noise {noise!r}: expected one of {noise_profiles()}")
        train = _mapping(spec.get("train"), f"{where}: train")
        for section, names in RUNNER_FIELDS.items():
            taken = sorted(n for n in names if n in _mapping(train.get(section), f"{where}: train.{section}"))
            if taken:
                raise ConfigError(f"{where}: train.{section}.{taken[0]} is set by the runner, not by a variant")
        variant = Variant(str(name), str(spec.get("description", "")), noise, merge(common, train))
        try:
            config = variant.config(base)
        except ConfigError as exc:
            raise ConfigError(f"{where}: {exc}") from None
        window_set = "goal_rate_window" in _mapping(variant.train.get("exploration"), f"{where}: train.exploration")
        if window_set and config.exploration.goal_rate != "window":
            raise ConfigError(
                f"{where}: train.exploration.goal_rate_window is set but exploration.goal_rate is "
                f"{config.exploration.goal_rate!r}: the window is read only by goal_rate 'window'"
            )
        variants[str(name)] = variant
    default = data.get("default", next(iter(variants)))
    if default not in variants:
        raise ConfigError(f"{path}: default: unknown variant {default!r}; valid: {', '.join(variants)}")
    return Variants(path, default, variants)
