"""`debrisjax checkcases [--cases 1,2,3,6,7,8,9,10] --out DIR`: the NASA atmospheric check
cases (NASA/TM-2015-218675) with the 6-DOF model, 30 s each.

Writes `DIR/case_NN.csv` (the TM's column names and English units at its 0.1 s output times)
and `DIR/checkcases.json`: per case its title, wall time and, where the TM's reference run is
shipped (cases 1, 2 and 6), the largest deviation per variable, absolute and as a percentage
of the largest |reference| value. Exit codes: 0 every case ran, 1 a case did not run to 30 s,
2 usage error.
"""

import pathlib
import time

CASE_NUMBERS = (1, 2, 3, 6, 7, 8, 9, 10)
"""The atmospheric check cases debrisjax runs."""
SUMMARY_VARIABLES = (
    "altitudeMsl_ft",
    "feVelocity_ft_s_X",
    "feVelocity_ft_s_Y",
    "feVelocity_ft_s_Z",
    "eulerAngle_deg_Yaw",
    "eulerAngle_deg_Pitch",
    "eulerAngle_deg_Roll",
    "bodyAngularRateWrtEi_deg_s_Roll",
    "bodyAngularRateWrtEi_deg_s_Pitch",
    "bodyAngularRateWrtEi_deg_s_Yaw",
)
"""The variables printed per case (all are in checkcases.json)."""


def register(commands) -> None:
    """Add the `checkcases` sub-command."""
    parser = commands.add_parser("checkcases", help="run the NASA atmospheric check cases")
    parser.add_argument(
        "--cases",
        default=",".join(map(str, CASE_NUMBERS)),
        metavar="N,N,...",
        help="comma-separated case numbers (default: %(default)s)",
    )
    parser.add_argument(
        "--out",
        type=pathlib.Path,
        default=pathlib.Path("checkcases"),
        metavar="DIR",
        help="output folder (default: %(default)s)",
    )
    parser.set_defaults(run=_run)


def _case_numbers(text: str) -> list[int]:
    from debrisjax.io import ConfigError

    numbers = []
    for item in text.split(","):
        try:
            number = int(item)
        except ValueError:
            number = None
        if number not in CASE_NUMBERS:
            raise ConfigError(
                f"--cases: {item.strip()!r} is not a check case: must be one of "
                f"{', '.join(map(str, CASE_NUMBERS))}"
            )
        numbers.append(number)
    return sorted(set(numbers))


def _run(args) -> int:
    numbers = _case_numbers(args.cases)
    import numpy as np

    from debrisjax import checkcases
    from debrisjax.io import checkcase_reference, writable_folder, write_checkcase_csv, write_json

    out = writable_folder(args.out)
    report, all_ran = {}, True
    for number in numbers:
        case = checkcases.CASES[number]
        start = time.perf_counter()
        trajectory = checkcases.run_case(case)
        table = checkcases.tm_table(trajectory)
        ran = bool(np.all(np.asarray(trajectory.valid))) and all(
            bool(np.all(np.isfinite(v))) for v in table.values()
        )
        all_ran &= ran
        write_checkcase_csv(out / f"case_{number:02d}.csv", table)
        entry = {"title": case.title, "ran": ran, "wall_time_s": time.perf_counter() - start}
        reference = checkcase_reference(number)
        entry["reference"] = None if reference is None else reference[0]
        if reference is not None:
            entry["deviations"] = checkcases.deviations(table, reference[1])
        report[f"{number:02d}"] = entry
        _print_case(number, entry)
    settings = {"solver": "tsit5", "rtol": checkcases.TOLERANCE, "atol": checkcases.TOLERANCE}
    write_json(out / "checkcases.json", {"settings": settings, "cases": report})
    print(f"wrote {len(numbers)} case CSVs and checkcases.json to {out}")
    return 0 if all_ran else 1


def _print_case(number: int, entry: dict) -> None:
    print(f"case {number:2d}  {entry['title']}  ({entry['wall_time_s']:.1f} s)")
    if "deviations" not in entry:
        print("    (no reference run shipped)")
        return
    for name in SUMMARY_VARIABLES:
        found = entry["deviations"][name]
        percent = found["percent_of_max_reference"]
        share = "" if percent is None else f"  ({percent:.2g} % of max |ref|)"
        print(f"    {name:34s} {found['max_abs_deviation']:.3g}{share}")
