"""`debrisjax presets`: list the named body presets with their sources."""

import textwrap


def register(commands) -> None:
    """Add the `presets` sub-command."""
    parser = commands.add_parser("presets", help="list the body presets ([body] preset = NAME)")
    parser.set_defaults(run=_run)


def _run(args) -> int:
    from debrisjax.io import parse_quantity
    from debrisjax.presets import preset_body, preset_info, preset_names

    print(f"{'name':<24} {'mass [kg]':>10} {'length [m]':>11}  aero model")
    for name in preset_names():
        body, info = preset_body(name), preset_info(name)
        mass = parse_quantity(body["mass"], "mass", f"{name}.mass")
        length = parse_quantity(body["length"], "length", f"{name}.length")
        print(f"{name:<24} {mass:>10.4g} {length:>11.4g}  {body['aero']['model']}")
        print(textwrap.indent(textwrap.fill(info["description"], 90), "    "))
        print(textwrap.indent(textwrap.fill(f"source: {info['source']}", 90), "    "))
    return 0
