"""Hostile input through the command line: every case exits 2 with exactly one `error:` line
on stderr, naming the config key at fault, with no traceback and within 30 s.

Most cases run in-process through `main` (they fail at config validation, before any JAX
work); those that used to hang or crash the interpreter run as subprocesses.
"""

import json
import os
import pathlib
import socket
import subprocess
import sys
import threading

import pytest

from debrisjax.cli import main
from debrisjax.cli._main import MAX_ERROR_CHARS
from debrisjax.io import default_config_path

EXAMPLES = default_config_path().parent
DEFAULT = (EXAMPLES / "default.toml").read_text()
FOOTPRINT = (EXAMPLES / "footprint.toml").read_text()
SAFETY = (
    (EXAMPLES / "safety_area.toml")
    .read_text()
    .replace('"population_strip.csv"', repr(str(EXAMPLES / "population_strip.csv")))
    .replace('"launch_trajectory.csv"', repr(str(EXAMPLES / "launch_trajectory.csv")))
)


def edit(text: str, *pairs) -> str:
    """`text` with each (old, new) replaced; old must occur."""
    for old, new in pairs:
        assert old in text, old
        text = text.replace(old, new)
    return text


def body(old, new):
    return edit(DEFAULT, (old, new))


def with_table(text, table: str, lines: str) -> str:
    """`text` with `lines` appended as a new `[table]`."""
    return f"{text}\n[{table}]\n{lines}\n"


def wind(profile: str) -> str:
    return with_table(DEFAULT, "wind", f"profile = {profile!r}")


def dispersion(old, new):
    return edit(FOOTPRINT, (old, new))


WITHOUT_BODY = DEFAULT[DEFAULT.index("[initial]") :]
CD0 = '"body.aero.CD0" = { dist = "normal", std = 0.04 }'
CORRELATION = "correlation = [[1.0, 0.5], [0.5, 1.0]]"
BIG = "[" + ",".join("[" + ",".join(["0.5"] * 1000) + "]" for _ in range(1000)) + "]"
WIND_CSV = {
    "quote.csv": 'altitude,speed\n0,3\n1," 2\n",3\n5000,4\n',  # an open quote on line 3
    "nocolumn.csv": "altitude,velocity\n0,3\n1000,8\n",
    "short.csv": "altitude,speed\n0,3\n1000\n",
    "word.csv": "altitude,speed\n0,3\n1000,fast\n",
    "empty.csv": "",
    "binary.csv": bytes(range(256)) * 4,
}
TRAJECTORY_CSV = {
    "traj_quote.csv": "time [s],x [km],altitude [km],speed [m/s],flight_path_angle [deg]\n"
    '0,0,0,0,90\n10," 1\n",1,100,80\n20,2,3,200,70\n',
    "traj_short.csv": "time [s],x [km],altitude [km],speed [m/s],flight_path_angle [deg]\n"
    "0,0,0,0,90\n10,1\n",
}

# (case id, command, config text or None, extra arguments, key the message must name)
CASES = [
    # [body]
    ("mass-word", "validate", body('"100 kg"', '"abc"'), [], "body.mass"),
    ("mass-negative", "validate", body('"100 kg"', '"-1 kg"'), [], "body.mass"),
    ("mass-nan", "validate", body('"100 kg"', '"nan kg"'), [], "body.mass"),
    ("mass-inf", "validate", body('"100 kg"', "inf"), [], "body.mass"),
    ("mass-bool", "validate", body('"100 kg"', "true"), [], "body.mass"),
    ("mass-list", "validate", body('"100 kg"', "[100]"), [], "body.mass"),
    ("mass-table", "validate", body('"100 kg"', "{ kg = 100 }"), [], "body.mass"),
    ("mass-1e308", "validate", body('"100 kg"', "1e308"), [], "body.mass"),
    ("mass-huge-int", "validate", body('"100 kg"', "1" + "0" * 400), [], "body.mass"),
    ("mass-4400-digits", "validate", body('"100 kg"', "1" * 4400), [], "case.toml"),
    ("mass-wrong-unit", "validate", body('"100 kg"', '"100 m"'), [], "body.mass"),
    ("mass-unit-terms", "validate", body('"100 kg"', '"1 ' + "*".join(["kg"] * 20000) + '"'),
     [], "body.mass"),
    ("mass-power-tower", "validate", body('"100 kg"', '"10**10**10 kg"'), [], "body.mass"),
    ("mass-nested-powers", "validate", body('"100 kg"', '"((((10**99)**99)**99)**99)**99 kg"'),
     [], "body.mass"),
    ("mass-complex", "validate", body('"100 kg"', '"1j kg"'), [], "body.mass"),
    ("length-zero", "validate", body('"2 m"', '"0 m"'), [], "body.length"),
    ("length-negative", "validate", body('"2 m"', '"-2 m"'), [], "body.length"),
    ("length-zero-linear", "validate",
     edit(DEFAULT, ('"2 m"', '"0 m"'), ('"full_circle"', '"linear"'), ("CW = 10.0", "")),
     [], "body.length"),
    ("radius-zero", "validate", body('"0.15 m"', '"0 m"'), [], "body.radius"),
    ("radius-too-large", "validate", body('"0.15 m"', '"2 km"'), [], "body.radius"),
    ("inertia-negative", "validate", body('name = "upper stage"', 'inertia = "-1 kg*m^2"'),
     [], "body.inertia"),
    ("area-wrong-unit", "validate", body('name = "upper stage"', 'reference_area = "1 m"'),
     [], "body.reference_area"),
    ("cp-cm-huge", "validate", body('"0.1 m"', '"1e9 m"'), [], "body.cp_cm_distance"),
    ("body-unknown-key", "validate", body('name = "upper stage"', "colour = 1"), [],
     "body.colour"),
    ("body-preset-unknown", "validate", body('name = "upper stage"', 'preset = "zeppelin"'),
     [], "body.preset"),
    ("body-not-table", "validate", "body = 5\n" + WITHOUT_BODY, [], "body"),
    ("no-body", "validate", WITHOUT_BODY, [], "body"),
    # [body.aero]
    ("CD0-negative", "validate", body("CD0 = 0.4", "CD0 = -0.1"), [], "body.aero.CD0"),
    ("CD0-word", "validate", body("CD0 = 0.4", 'CD0 = "x"'), [], "body.aero.CD0"),
    ("CD0-nan-string", "validate", body("CD0 = 0.4", 'CD0 = "nan"'), [], "body.aero.CD0"),
    ("CD0-inf", "validate", body("CD0 = 0.4", "CD0 = inf"), [], "body.aero.CD0"),
    ("CMq-positive", "validate", body("CMq = -20.0", "CMq = 5.0"), [], "body.aero.CMq"),
    ("aero-model-unknown", "validate", body('"full_circle"', '"magic"'), [], "body.aero.model"),
    ("aero-model-number", "validate", body('"full_circle"', "3"), [], "body.aero.model"),
    ("aero-unknown-key", "validate", body("CW = 10.0", "CW = 10.0\nCX = 1"), [],
     "body.aero.CX"),
    # [initial]
    ("altitude-mass", "validate", body('"10 km"', '"10 kg"'), [], "initial.altitude"),
    ("altitude-below-ground", "validate", body('"10 km"', '"-5 km"'), [], "initial.altitude"),
    ("altitude-above-model", "validate", body('"10 km"', '"2000 km"'), [], "initial.altitude"),
    ("speed-negative", "validate", body('"300 m/s"', '"-300 m/s"'), [], "initial.speed"),
    ("speed-missing", "validate", body('speed = "300 m/s"', ""), [], "initial.speed"),
    ("angle-length", "validate", body('"30 deg"', '"30 m"'), [], "initial.flight_path_angle"),
    ("pitch-rate-hertz", "validate", body('"0 deg/s"', '"1 Hz"'), [], "initial.pitch_rate"),
    ("initial-unknown", "validate", body('x = "0 m"', 'z = "0 m"'), [], "initial.z"),
    # [atmosphere], [wind]
    ("atmosphere-unknown", "validate", body('"ussa76"', '"mars"'), [], "atmosphere.model"),
    ("atmosphere-no-density", "validate", body('"ussa76"', '"constant"'), [],
     "atmosphere.density"),
    ("density-scale-zero", "validate", body('model = "ussa76"', 'density_scale = 0'), [],
     "atmosphere.density_scale"),
    ("wind-speed-mass", "validate", with_table(DEFAULT, "wind", 'speed = "10 kg"'), [],
     "wind.speed"),
    ("wind-both", "validate",
     with_table(DEFAULT, "wind", 'speed = "1 m/s"\nprofile = "x.csv"'), [], "wind"),
    ("wind-missing-file", "validate", wind("nowhere.csv"), [], "wind.profile"),
    ("wind-directory", "validate", wind("/tmp"), [], "wind.profile"),
    ("wind-device", "validate", wind("/dev/null"), [], "wind.profile"),
    ("wind-environ", "validate", wind("/proc/self/environ"), [], "wind.profile"),
    ("wind-open-quote", "validate", wind("quote.csv"), [], "wind.profile"),
    ("wind-no-column", "validate", wind("nocolumn.csv"), [], "wind.profile"),
    ("wind-short-row", "validate", wind("short.csv"), [], "wind.profile"),
    ("wind-word", "validate", wind("word.csv"), [], "wind.profile"),
    ("wind-empty", "validate", wind("empty.csv"), [], "wind.profile"),
    ("wind-binary", "validate", wind("binary.csv"), [], "wind.profile"),
    # [simulation], [site], top level
    ("model-unknown", "validate", body('model = "planar"', 'model = "orbit"'), [],
     "simulation.model"),
    ("third-order-ussa76", "validate",
     body('model = "planar"', 'model = "freefall_third_order"'), [], "simulation.model"),
    ("solver-unknown", "validate", body('"tsit5"', '"rk4"'), [], "simulation.solver"),
    ("rtol-zero", "validate", body("rtol = 1e-8", "rtol = 0"), [], "simulation.rtol"),
    ("max-time-negative", "validate", body('"1 h"', '"-1 s"'), [], "simulation.max_time"),
    ("output-step-tiny", "validate", body('"0.1 s"', '"1e-9 s"'), [], "simulation.output_step"),
    ("max-steps-1e19", "validate", DEFAULT + "max_steps = 10000000000000000000\n", [],
     "simulation.max_steps"),
    ("max-steps-zero", "validate", DEFAULT + "max_steps = 0\n", [], "simulation.max_steps"),
    ("max-steps-float", "validate", DEFAULT + "max_steps = 1.5\n", [], "simulation.max_steps"),
    ("max-steps-word", "validate", DEFAULT + 'max_steps = "many"\n', [],
     "simulation.max_steps"),
    ("gravity-unknown", "validate", body('"constant"', '"moon"'), [], "simulation.gravity"),
    ("ground-mass", "validate", body('ground_altitude = "0 m"', 'ground_altitude = "5 kg"'),
     [], "simulation.ground_altitude"),
    ("branch-planar", "validate", DEFAULT + 'branch = "plus"\n', [], "simulation.branch"),
    ("latitude-100", "validate",
     with_table(DEFAULT, "site", 'latitude = "100 deg"\nlongitude = "0 deg"'), [],
     "site.latitude"),
    ("site-no-longitude", "validate", with_table(DEFAULT, "site", 'latitude = "10 deg"'), [],
     "site.longitude"),
    ("name-number", "validate", body('name = "sounding-rocket-upper-stage"', "name = 5"), [],
     "name"),
    ("top-unknown", "validate", "foo = 1\n" + DEFAULT, [], "foo"),
    # whole files
    ("toml-syntax", "validate", body("[initial]", "[initial"), [], "case.toml"),
    ("toml-empty", "validate", "", [], "body"),
    ("toml-binary", "validate", b"\x00\xff\xfe" * 100, [], "case.toml"),
    ("toml-nested-arrays", "validate", "x = " + "[" * 20000 + "]" * 20000 + "\n", [],
     "case.toml"),
    ("toml-nested-tables", "validate",
     FOOTPRINT + "[dispersion." + ".".join(["a"] * 3000) + "]\nb = 1\n", [], "dispersion"),
    ("config-missing", "validate", None, ["nowhere.toml"], "nowhere.toml"),
    ("config-directory", "validate", None, ["."], "directory"),
    ("config-device", "validate", None, ["/dev/zero"], "/dev/zero"),
    # [dispersion]
    ("dist-list", "validate", dispersion('dist = "normal", std = 0.04', 'dist = ["normal"]'),
     [], "body.aero.CD0"),
    ("dist-unknown", "validate", dispersion('"normal", std = 0.04', '"gaussian", std = 0.04'),
     [], "body.aero.CD0"),
    ("dist-unknown-key", "validate", dispersion(CD0, '"body.foo" = { dist = "normal", std = 1 }'),
     [], "body.foo"),
    ("dist-std-negative", "validate", dispersion("std = 0.04", "std = -1"), [], "std"),
    ("dist-std-missing", "validate", dispersion(", std = 0.04", ""), [], "std"),
    ("dist-std-unit", "validate", dispersion("std = 0.04", 'std = "1 m"'), [], "std"),
    ("dist-extra-key", "validate", dispersion("std = 0.04", "std = 0.04, skew = 1"), [],
     "skew"),
    ("dist-uniform-reversed", "validate", dispersion('low = "0 deg", high = "360 deg"',
     'low = "360 deg", high = "0 deg"'), [], "high"),
    ("dist-lognormal-sigma", "validate", dispersion("sigma = 0.15", "sigma = -0.15"), [],
     "sigma"),
    ("dist-truncated-bounds", "validate", dispersion('low = "90 kg"', 'low = "200 kg"'), [],
     "body.mass"),
    ("dist-not-table", "validate", dispersion(CD0, '"body.aero.CD0" = 5'), [],
     "dispersion.body.aero.CD0"),
    ("dispersion-number", "validate", "dispersion = 5\n" + DEFAULT, [], "dispersion"),
    ("mvn-asymmetric", "validate",
     dispersion(CORRELATION, "correlation = [[1.0, 0.5], [0.2, 1.0]]"), [], "correlation"),
    ("mvn-not-definite", "validate",
     dispersion(CORRELATION, "correlation = [[1.0, 1.5], [1.5, 1.0]]"), [], "correlation"),
    ("mvn-huge-matrix", "validate", dispersion(CORRELATION, f"correlation = {BIG}"), [],
     "correlation"),
    ("mvn-keys-string", "validate", dispersion('keys = ["initial.speed", '
     '"initial.flight_path_angle"]', 'keys = "initial.speed"'), [], "keys"),
    ("mvn-std-short", "validate", dispersion('std = ["10 m/s", "1 deg"]', 'std = ["10 m/s"]'),
     [], "std"),
    # command-line flags
    ("simulate-bogus-flag", "simulate", DEFAULT, ["--bogus"], "--bogus"),
    ("validate-no-config", "validate", None, [], "config"),
    ("no-command", None, None, [], "COMMAND"),
    ("unknown-command", "fly", None, [], "fly"),
    ("footprint-no-samples", "footprint", FOOTPRINT, [], "--samples"),
    ("footprint-samples-word", "footprint", FOOTPRINT, ["--samples", "many"], "--samples"),
    ("footprint-samples-zero", "footprint", FOOTPRINT, ["--samples", "0"], "samples"),
    ("footprint-chunk-zero", "footprint", FOOTPRINT, ["--samples", "4", "--chunk", "0"],
     "chunk"),
    ("footprint-seed-negative", "footprint", FOOTPRINT, ["--samples", "4", "--seed", "-1"],
     "seed"),
    ("footprint-workers-zero", "footprint", FOOTPRINT, ["--samples", "4", "--workers", "0"],
     "workers"),
    ("footprint-workers-and-scheduler", "footprint", FOOTPRINT,
     ["--samples", "4", "--workers", "2", "--scheduler", "tcp://127.0.0.1:1"], "--scheduler"),
    ("footprint-scheduler-not-address", "footprint", FOOTPRINT,
     ["--samples", "4", "--scheduler", "no such thing"], "scheduler"),
    ("footprint-batch", "footprint", (EXAMPLES / "batch.toml").read_text(), ["--samples", "4"],
     "debrisjax simulate"),
    ("footprint-no-dispersion", "footprint", DEFAULT, ["--samples", "4"], "dispersion"),
    ("sweep-negative-values", "sweep", DEFAULT, ["--param", "body.mass", "--values", "-1,0.4"],
     "body.mass"),
    ("sweep-negative-range", "sweep", DEFAULT,
     ["--param", "body.mass", "--range", "-5 kg:5 kg:3"], "body.mass"),
    ("sweep-range-bad", "sweep", DEFAULT, ["--param", "body.mass", "--range", "1:2"],
     "--range"),
    ("sweep-no-param", "sweep", DEFAULT, ["--values", "1,2"], "--param"),
    ("sweep-unknown-param", "sweep", DEFAULT, ["--param", "body.colour", "--values", "1,2"],
     "body.colour"),
    ("sweep-batch", "sweep", (EXAMPLES / "batch.toml").read_text(),
     ["--param", "body.mass", "--values", "1,2"], "body"),
    ("sensitivity-bad-mode", "sensitivity", DEFAULT, ["--mode", "psychic"], "--mode"),
    ("sensitivity-fd-step-word", "sensitivity", DEFAULT, ["--fd-step", "small"], "--fd-step"),
    ("analytic-ussa76", "analytic", DEFAULT, [], "atmosphere.model"),
    ("presets-extra", "presets", None, ["--bogus"], "--bogus"),
    ("safety-samples-one", "safety-area", SAFETY, ["--samples", "1"], "--samples"),
    ("safety-samples-huge", "safety-area", SAFETY, ["--samples", "1000000000000"], "memory"),
    ("safety-traj-quote", "safety-area",
     edit(SAFETY, (repr(str(EXAMPLES / "launch_trajectory.csv")), '"traj_quote.csv"')), [],
     "launch.trajectory"),
    ("safety-traj-short", "safety-area",
     edit(SAFETY, (repr(str(EXAMPLES / "launch_trajectory.csv")), '"traj_short.csv"')), [],
     "launch.trajectory"),
    ("safety-population-environ", "safety-area",
     edit(SAFETY, (repr(str(EXAMPLES / "population_strip.csv")), '"/proc/self/environ"')), [],
     "population.strip"),
    # [calibration] and `debrisjax calibrate`
    ("calibration-number", "validate", "calibration = 5\n" + DEFAULT, [], "calibration"),
    ("calibration-no-file", "validate", DEFAULT + '[calibration]\nuse = "covariance"\n', [],
     "calibration.file"),
    ("calibration-environ", "validate", DEFAULT + '[calibration]\nfile = "/proc/self/environ"\n',
     [], "calibration.file"),
    ("calibrate-track-missing", "calibrate", DEFAULT, ["nowhere.csv", "--fit", "body.aero.CD0"],
     "nowhere.csv"),
    ("calibrate-track-environ", "calibrate", DEFAULT,
     ["/proc/self/environ", "--fit", "body.aero.CD0"], "/proc/self/environ"),
    ("calibrate-track-folder", "calibrate", DEFAULT, [".", "--fit", "body.aero.CD0"],
     "directory"),
    ("calibrate-starts-word", "calibrate", DEFAULT, [".", "--fit", "x", "--starts", "many"],
     "--starts"),
]  # fmt: skip


def check_stderr(err: str, key: str) -> str:
    """The one `error:` line of `err`, checked: it names `key`, is at most the cap, and
    nothing in `err` is a traceback or echoes the environment."""
    lines = [line for line in err.splitlines() if line.startswith("error:")]
    assert len(lines) == 1, err[-2000:]
    assert "Traceback" not in err and "zip()" not in err
    assert "PATH=" not in err and "HOME=" not in err  # no file contents (/proc/self/environ)
    assert key in lines[0], lines[0]
    assert len(lines[0]) <= len("error: ") + MAX_ERROR_CHARS
    return lines[0]


@pytest.fixture
def folder(tmp_path, monkeypatch):
    """A working folder with the CSV files of the cases; the environment is restored after
    (footprint sets XLA_FLAGS)."""
    for name, content in {**WIND_CSV, **TRAJECTORY_CSV}.items():
        path = tmp_path / name
        path.write_bytes(content) if isinstance(content, bytes) else path.write_text(content)
    monkeypatch.setenv("XLA_FLAGS", os.environ.get("XLA_FLAGS", ""))
    monkeypatch.chdir(tmp_path)
    return tmp_path


def argv(folder: pathlib.Path, command, config, extra) -> list[str]:
    if config is None:
        return [c for c in [command] if c] + extra
    path = folder / "case.toml"
    path.write_bytes(config) if isinstance(config, bytes) else path.write_text(config)
    return [command, str(path), *extra, *(["--out", str(folder / "out")] if command in
            ("simulate", "footprint", "sweep", "sensitivity", "safety-area") else [])]  # fmt: skip


def test_the_corpus_is_large_and_distinct():
    assert len(CASES) >= 80
    assert len({case[0] for case in CASES}) == len(CASES)


@pytest.mark.parametrize(
    "command, config, extra, key", [c[1:] for c in CASES], ids=[c[0] for c in CASES]
)
def test_hostile_case_exits_2_with_one_error_line(folder, capsys, command, config, extra, key):
    assert main(argv(folder, command, config, extra)) == 2
    check_stderr(capsys.readouterr().err, key)


def test_long_error_lines_are_cut(folder, capsys):
    config = dispersion(CORRELATION, f"correlation = {BIG}")
    assert main(argv(folder, "validate", config, [])) == 2
    line = check_stderr(capsys.readouterr().err, "correlation")
    assert line.endswith("...") and len(line) == len("error: ") + MAX_ERROR_CHARS


def test_messages_say_what_is_wrong_with_a_file(folder, capsys):
    expected = {
        "/tmp": "is a directory",
        "/dev/null": "not a regular file",
        "quote.csv": "line 4, column 1 (altitude): not a number",
        "short.csv": "line 3, column 2 (speed): missing",
        "binary.csv": "not a UTF-8 text file",
    }
    for profile, words in expected.items():
        assert main(argv(folder, "validate", wind(profile), [])) == 2
        assert words in check_stderr(capsys.readouterr().err, "wind.profile")


def test_footprint_resume_with_a_damaged_manifest(folder, capsys):
    out = folder / "out"
    out.mkdir()
    for manifest, missing in [
        ({"format": 1, "chunks": []}, "identity"),
        ({"format": 1, "identity": {}}, "chunks"),
        ({"format": 1, "identity": {}, "chunks": [{"index": 0, "file": "chunk-000000.parquet"}]},
         "rows, sha256"),
        ({"format": 1, "identity": {}, "chunks": [
            {"index": 0, "file": "../../x", "rows": 1, "sha256": "0"}]}, "chunk file name"),
    ]:  # fmt: skip
        (out / "manifest.json").write_text(json.dumps(manifest))
        code = main(argv(folder, "footprint", FOOTPRINT, ["--samples", "4", "--resume"]))
        assert code == 2
        assert missing in check_stderr(capsys.readouterr().err, "manifest.json")


def test_sweep_takes_negative_values():
    from debrisjax.cli._main import _parser

    parser = _parser()
    for option, value in [("--values", "-1,0.4"), ("--values", "-.5"), ("--range", "-5:5:3")]:
        args = parser.parse_args(["sweep", "c.toml", "--param", "initial.x", option, value])
        assert getattr(args, option[2:]) == value


# The cases that hung, crashed the interpreter or took minutes, as real processes.


def _listener(answer: bytes | None):
    """A TCP service on 127.0.0.1 that accepts connections and sends `answer` (None: never
    answers); its port. Runs until the test process ends."""
    server = socket.create_server(("127.0.0.1", 0))

    def serve():
        held = []
        while True:
            connection, _ = server.accept()
            held.append(connection)
            if answer is not None:
                connection.sendall(answer)

    threading.Thread(target=serve, daemon=True).start()
    return server.getsockname()[1]


def run_cli(args: list[str], cwd: pathlib.Path) -> subprocess.CompletedProcess:
    env = {**os.environ, "DEBRISJAX_CACHE_DIR": str(cwd / "cache")}
    return subprocess.run(
        [sys.executable, "-m", "debrisjax.cli", *args],
        capture_output=True,
        text=True,
        env=env,
        cwd=cwd,
        timeout=30,
    )


@pytest.mark.parametrize(
    "answer",
    [None, b"HTTP/1.1 400 Bad Request\r\nContent-Length: 0\r\n\r\n", b"\xff" * 64],
    ids=["silent", "http", "garbage"],
)
def test_scheduler_that_is_not_dask_fails_within_30_s(folder, answer):
    port = _listener(answer)
    args = argv(folder, "footprint", FOOTPRINT, ["--samples", "4"])
    result = run_cli([*args, "--scheduler", f"tcp://127.0.0.1:{port}"], folder)
    assert result.returncode == 2
    check_stderr(result.stderr, "scheduler")
    assert not list(folder.rglob("manifest.json"))  # nothing stored: a rerun needs no --resume


@pytest.mark.parametrize(
    "config, key",
    [
        ("x = " + "[" * 20000 + "]" * 20000 + "\n", "case.toml"),
        (FOOTPRINT + "[dispersion." + ".".join(["a"] * 3000) + "]\nb = 1\n", "dispersion"),
        (body('"100 kg"', '"' + "1" * 200000 + ' kg"'), "body.mass"),
        (body('"100 kg"', '"10**10**10 kg"'), "body.mass"),
        (DEFAULT + "max_steps = 10000000000000000000\n", "simulation.max_steps"),
        (dispersion('dist = "normal", std = 0.04', 'dist = ["normal"]'), "body.aero.CD0"),
    ],
    ids=["nested-arrays", "nested-tables", "200000-digits", "power-tower", "max-steps", "dist"],
)
def test_former_crashes_in_a_real_process(folder, config, key):
    command = "simulate" if "max_steps" in config else "validate"
    result = run_cli(argv(folder, command, config, ["--no-plots"] * (command == "simulate")),
                     folder)  # fmt: skip
    assert result.returncode == 2
    check_stderr(result.stderr, key)


def test_config_device_is_refused_in_a_real_process(folder):
    result = run_cli(["validate", "/dev/zero"], folder)
    assert result.returncode == 2
    assert "not a regular file" in check_stderr(result.stderr, "/dev/zero")
