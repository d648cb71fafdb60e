"""`debrisjax analytic CONFIG`: the small-angle closed form of a scenario (docs/model.md
section 3c).

Prints the regime, beta, mu, disc, the roots, T, W, the initial oscillation period and the
large-time limits of the free-fall-coordinate model's small-angle solution. The closed form needs
a constant density: a scenario with another `atmosphere.model` is a config error (exit 2) unless
`--release-density` is given, which evaluates the density at the release altitude (a printed
note says so). A nonzero `body.aero.CMq` is dropped (C_Mq = 0 in the closed form), with a note.
Exit codes: 0 success, 2 config or usage error (`error: ...` on stderr).
"""

import pathlib


def register(commands) -> None:
    """Add the `analytic` sub-command to the `debrisjax` sub-parsers `commands`."""
    cmd = commands.add_parser(
        "analytic", help="print the small-angle closed-form regime and limits of a scenario"
    )
    cmd.add_argument("config", type=pathlib.Path, help="TOML scenario file")
    cmd.add_argument(
        "--release-density",
        action="store_true",
        help="for a non-constant atmosphere, use its density at the release altitude",
    )
    cmd.set_defaults(run=run)


def _density(scenario, release_density: bool) -> tuple[float, str | None]:
    from debrisjax import ConstantDensity
    from debrisjax.io import ConfigError

    atmosphere = scenario.atmosphere
    if isinstance(atmosphere, ConstantDensity):
        return float(atmosphere.rho), None
    model = scenario.resolved.get("atmosphere", {}).get("model", type(atmosphere).__name__)
    altitude = float(scenario.initial.altitude)
    if not release_density:
        raise ConfigError(
            f"atmosphere.model = {model!r}: the small-angle closed form needs a constant density "
            '(atmosphere.model = "constant" with a density); or pass --release-density to use '
            "the density at the release altitude",
            key="atmosphere.model",
        )
    rho = float(atmosphere.density(altitude))
    return rho, (
        f"note: atmosphere.model = {model!r}: using its density at the release altitude "
        f"{altitude:g} m, rho = {rho:.6g} kg/m^3, as a constant"
    )


def run(args) -> int:
    """Load the scenario, print the closed form's constants; returns the exit code."""
    from debrisjax.analytic import SmallAngleParameters
    from debrisjax.io import ConfigError, load_scenario, planar_only

    scenario = planar_only(load_scenario(args.config), "analytic")
    aero = _small_angle_aero(scenario)
    rho, note = _density(scenario, args.release_density)
    if not rho > 0.0:
        raise ConfigError(
            f"atmosphere.density = {rho!r} kg/m^3: the closed form needs rho > 0",
            key="atmosphere.density",
        )
    params = SmallAngleParameters.from_body(
        scenario.body, scenario.initial, rho, ignore_damping=True
    )
    print(
        f"{scenario.name}: small-angle closed form (docs/model.md section 3c), "
        f"rho = {rho:.6g} kg/m^3"
    )
    for line in _notes(scenario, aero, note):
        print(f"  {line}")
    for key, value in _rows(params):
        print(f"  {key:<13} {value}")
    return 0


def _small_angle_aero(scenario):
    """The scenario's aero model, refused (`ConfigError`) unless the closed form applies:
    a linear or full-circle law with CD0 > 0, released at V0 > 0."""
    from debrisjax import FullCircleAero, LinearAero
    from debrisjax.io import ConfigError

    aero = scenario.body.aero
    if not isinstance(aero, LinearAero | FullCircleAero):
        model = scenario.resolved["body"]["aero"]["model"]
        raise ConfigError(
            f"body.aero.model = {model!r}: the small-angle closed form needs the slopes CD0, "
            "CL_alpha, CM_alpha of model 'linear' or 'full_circle'",
            key="body.aero.model",
        )
    if not float(aero.CD0) > 0.0:
        raise ConfigError(
            f"body.aero.CD0 = {float(aero.CD0)!r}: the closed form needs CD0 > 0",
            key="body.aero.CD0",
        )
    if not float(scenario.initial.speed) > 0.0:
        raise ConfigError(
            f"initial.speed = {float(scenario.initial.speed)!r} m/s: the closed form needs V0 > 0",
            key="initial.speed",
        )
    return aero


def _notes(scenario, aero, density_note: str | None) -> list[str]:
    """What the closed form leaves out of the scenario: the density's note, C_Mq, wind."""
    notes = [density_note] if density_note else []
    if float(aero.CMq) != 0.0:
        notes.append(
            f"note: body.aero.CMq = {float(aero.CMq):g} ignored (the closed form has C_Mq = 0)"
        )
    wind = scenario.resolved.get("wind", {})
    if "profile" in wind or wind.get("speed", 0.0) != 0.0:
        notes.append("note: wind ignored (the free-fall-coordinate model has still air)")
    return notes


def _rows(params) -> list[tuple[str, str]]:
    """(name, text) of each printed constant of the closed form."""
    from debrisjax.analytic import (
        classify,
        limits,
        local_period,
        oscillation_frequency,
        regime_label,
        roots,
    )

    nu = roots(params)
    disc = float(params.disc)
    W = float(oscillation_frequency(params))
    if disc < 0:
        roots_text = f"{float(nu.plus):.6g} +/- {W:.6g} i (complex)"
    elif disc == 0:
        roots_text = f"{float(nu.plus):.6g} (double)"
    else:
        roots_text = f"nu+ = {float(nu.plus):.6g}, nu- = {float(nu.minus):.6g} (real)"
    rows = [
        ("regime", regime_label(int(classify(params)))),
        ("beta", f"{float(params.beta):.6g}   (CL_alpha/CD0)"),
        ("mu", f"{float(params.mu):.6g}   (qa CM_alpha/(k^2 CD0^2))"),
        ("disc", f"{disc:.6g}   ((1 + beta)^2 + 4 mu)"),
        ("roots", roots_text),
        ("T", f"{float(params.T):.6g} s   (1/(k CD0 V0); V = V0/(1 + t/T))"),
        ("W", f"{W:.6g}" + ("" if disc < 0 else "   (no oscillation)")),
    ]
    if disc < 0:
        rows.append(("period (t=0)", f"{float(local_period(params, 0.0)):.6g} s   (2 pi T/W)"))
    rows.append(("alpha'(0)", f"{float(params.alpha_dot0):.6g} rad/s   (free-fall model)"))
    lim = limits(params)
    if bool(lim.converges):
        rows.append(("t -> inf", f"alpha -> 0, gamma -> {float(lim.gamma_inf):.9g} rad, V -> 0"))
    else:
        rows.append(
            (
                "t -> inf",
                f"alpha ~ tau^{float(nu.plus):.6g}: no decay, gamma has no finite limit, V -> 0",
            )
        )
    return rows
