"""The command line's misuse corpus: every case exits 2 with one clear error line that names the
option (or the file or value) to fix, prints nothing on stdout and no traceback, and does so
before any simulation (each case here takes milliseconds to a second).

``{file}`` in a case stands for an existing plain file, ``{dir}`` for an existing directory and
``{text}`` for a file that is not TOML.
"""

import pytest

from amphijax.cli import main

P = ["planing", "--speed", "10", "--mass", "5000", "--beam", "2.5", "--lcg", "3", "--vcg", "0.7",
     "--deadrise-deg", "20"]
MC = ["montecarlo", "--samples", "8", "--dvarv", "0.05"]


def _planing(option, value):
    args = list(P)
    if option in args:
        args[args.index(option) + 1] = value
        return args
    return args + [option, value]


def _without(args, option):
    i = args.index(option)
    return args[:i] + args[i + 2:]


#: (argv, the word the error line must contain)
CASES = [
    # the command itself
    ([], "command"),
    (["fly"], "fly"),
    (["--bogus", "takeoff"], "--bogus"),
    # takeoff
    (["takeoff", "no-such-aircraft"], "no-such-aircraft"),
    (["takeoff", "/nonexistent/boat.toml"], "boat.toml"),
    (["takeoff", "{dir}"], "{dir}"),
    (["takeoff", "{text}"], "{text}"),
    (["takeoff", "--out"], "--out"),
    (["takeoff", "--out", "{file}"], "--out"),
    (["takeoff", "--jsn"], "--jsn"),
    (["takeoff", "ag600-class", "icon-a5"], "icon-a5"),
    # fleet
    (["fleet", "--aircraft", "no-such-aircraft"], "--aircraft"),
    (["fleet", "--model", "calm"], "--model"),
    (["fleet", "--out", "{file}"], "--out"),
    # hydrostatics
    (["hydrostatics", "no-such-aircraft"], "no-such-aircraft"),
    (["hydrostatics", "--out", "x"], "--out"),
    (["hydrostatics", "{text}"], "{text}"),
    # planing
    (_without(P, "--speed"), "--speed"),
    (_without(P, "--deadrise-deg"), "--deadrise-deg"),
    (_planing("--speed", "-1"), "--speed"),
    (_planing("--speed", "0"), "--speed"),
    (_planing("--speed", "inf"), "--speed"),
    (_planing("--speed", "1e308"), "--speed"),
    (_planing("--mass", "0"), "--mass"),
    (_planing("--mass", "1e9"), "--mass"),
    (_planing("--mass", "heavy"), "--mass"),
    (_planing("--beam", "0"), "--beam"),
    (_planing("--beam", "100"), "--beam"),
    (_planing("--lcg", "-1"), "--lcg"),
    (_planing("--vcg", "50"), "--vcg"),
    (_planing("--deadrise-deg", "-5"), "--deadrise-deg"),
    (_planing("--deadrise-deg", "45"), "--deadrise-deg"),
    (_planing("--thrust-angle-deg", "90"), "--thrust-angle-deg"),
    (_planing("--thrust-offset", "100"), "--thrust-offset"),
    (_planing("--hull-roughness-um", "-150"), "--hull-roughness-um"),
    (_planing("--hull-roughness-um", "1e6"), "--hull-roughness-um"),
    (_planing("--pitch-radius", "0"), "--pitch-radius"),
    (_planing("--pitch-radius", "-2"), "--pitch-radius"),
    # sensitivity
    (["sensitivity", "no-such-aircraft"], "no-such-aircraft"),
    (["sensitivity", "--change", "hull.step_x_m"], "--change"),
    (["sensitivity", "--change", "hull.step_x_m=0"], "--change"),
    (["sensitivity", "--change", "hull.step_x_m=abc"], "--change"),
    (["sensitivity", "--change", "nope=0.1"], "nope"),
    (["sensitivity", "--out", "{file}"], "--out"),
    (["sensitivity", "--checks"], "--checks"),
    # montecarlo
    (["montecarlo", "--dvarv", "0.05"], "--samples"),
    (["montecarlo", "--samples", "8"], "--dvarv"),
    (MC + ["--sea-state", "3"], "--sea-state"),
    (["montecarlo", "--samples", "0", "--dvarv", "0.05"], "--samples"),
    (["montecarlo", "--samples", "ten", "--dvarv", "0.05"], "--samples"),
    (["montecarlo", "--samples", "2.5", "--dvarv", "0.05"], "--samples"),
    (["montecarlo", "--samples", "100000000", "--dvarv", "0.05"], "--samples"),
    (["montecarlo", "--samples", "8", "--dvarv", "-0.1"], "--dvarv"),
    (["montecarlo", "--samples", "8", "--dvarv", "nan"], "--dvarv"),
    (["montecarlo", "--samples", "8", "--sea-state", "7"], "--sea-state"),
    (["montecarlo", "--samples", "8", "--sea-state", "3.5"], "--sea-state"),
    (MC + ["--seed", "-1"], "--seed"),
    (MC + ["--rtol", "0.5"], "--rtol"),
    (MC + ["--rtol", "0"], "--rtol"),
    (MC + ["--lanes", "0"], "--lanes"),
    (MC + ["--lanes", "3.5"], "--lanes"),
    (["montecarlo", "--samples", "2", "--hs-sweep", "0,abc"], "--hs-sweep"),
    (["montecarlo", "--samples", "2", "--hs-sweep", "0.5,0.25"], "--hs-sweep"),
    (["montecarlo", "--samples", "2", "--hs-sweep", "0,16"], "--hs-sweep"),
    (["montecarlo", "--samples", "2", "--hs-sweep", "0,0.5", "--hs", "0.5"], "--hs does not go"),
    (["montecarlo", "--samples", "2", "--hs-sweep", "0,0.5", "--sea-state", "3"], "--sea-state does not go"),
    (["montecarlo", "--samples", "2", "--hs-sweep", "0,0.5", "--design", "mass.cg_x_m"], "--design does not go"),
    (["montecarlo", "--samples", "2", "--hs-sweep", "0,,0.5"], "--hs-sweep"),
    (["montecarlo", "--samples", "2", "--hs-sweep", "0,0.005", "--gradient-samples", "0"], "Hs 0.005 m"),
    (["montecarlo", "--samples", "2", "--hs-sweep", "0,0.5", "--gradient-samples", "4"], "--gradient-samples"),
    (["montecarlo", "--samples", "2", "--hs-sweep", "0,0.5", "--unsafe-probability", "1.5"], "--unsafe-probability"),
    (MC + ["--unsafe-probability", "0.2"], "--unsafe-probability"),
    (MC + ["--unsafe-width", "0.2"], "--unsafe-width goes with --unsafe-gradient"),
    (MC + ["--unsafe-gradient", "--unsafe-width", "0"], "--unsafe-width"),
    (MC + ["--unsafe-gradient", "--unsafe-width", "nan"], "--unsafe-width"),
    (MC + ["--unsafe-gradient", "--unsafe-width", "2"], "--unsafe-width"),
    (MC + ["--unsafe-gradient", "--gradient-samples", "0"], "--unsafe-gradient needs gradient samples"),
    (["montecarlo", "--samples", "2", "--hs-sweep", "0,0.5", "--unsafe-gradient"], "--unsafe-gradient does not go"),
    (["montecarlo", "--samples", "2", "--hs-sweep", "0,0.5", "--unsafe-width", "0.1"], "--unsafe-width does not go"),
    (MC + ["--gradient-samples", "-1"], "--gradient-samples"),
    (MC + ["--design", "mass.cg_x_m,wingspan"], "wingspan"),
    (MC + ["--coordinator", "localhost"], "--coordinator"),
    (MC + ["--num-processes", "0"], "--num-processes"),
    (MC + ["--process-id", "-1"], "--process-id"),
    (MC + ["--out", "{file}"], "--out"),
    (["montecarlo", "no-such-aircraft", "--samples", "8", "--dvarv", "0.05"], "no-such-aircraft"),
    # trimtrack
    (["trimtrack", "no-such-aircraft"], "no-such-aircraft"),
    (["trimtrack", "--elevator-deg", "nan"], "--elevator-deg"),
    (["trimtrack", "--elevator-deg"], "--elevator-deg"),
    (["trimtrack", "--throttle", "1.5"], "--throttle"),
    (["trimtrack", "--throttle", "-0.1"], "--throttle"),
    (["trimtrack", "--max-speed", "0"], "--max-speed"),
    (["trimtrack", "--max-speed", "1000"], "--max-speed"),
    (["trimtrack", "--points", "3"], "--points"),
    (["trimtrack", "--points", "5000"], "--points"),
    (["trimtrack", "--points", "ten"], "--points"),
    (["trimtrack", "--out", "{file}"], "--out"),
]


def test_the_corpus_is_large():
    assert len(CASES) >= 60


@pytest.mark.parametrize("argv, word", CASES, ids=[" ".join(a)[:60] or "(nothing)" for a, _ in CASES])
def test_misuse_exits_2_with_one_clear_line(argv, word, tmp_path, capsys):
    (tmp_path / "plain.txt").write_text("not a directory\n")
    (tmp_path / "notes.toml").write_text("this is not = = TOML\n")
    (tmp_path / "a_dir").mkdir()
    fill = {"{file}": str(tmp_path / "plain.txt"), "{text}": str(tmp_path / "notes.toml"),
            "{dir}": str(tmp_path / "a_dir")}
    argv = [fill.get(a, a) for a in argv]
    word = fill.get(word, word)
    try:
        code = main(argv)
    except SystemExit as e:  # argparse's own errors
        code = e.code
    out, err = capsys.readouterr()
    assert code == 2, (code, err)
    assert out == "" and "Traceback" not in err
    last = err.strip().splitlines()[-1]
    assert "error:" in last and word in last, err
    assert len([line for line in err.splitlines() if "error" in line]) == 1, err
