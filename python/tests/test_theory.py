# Models, generate, Theory and its files: the exact terms are the C++ engine's.
import fractions
import json
import subprocess

import pytest

import deprit


def terms_of_json(terms):
    return [(fractions.Fraction(c), tuple(e), t, tuple(m)) for c, e, t, m in terms]


def test_shipped_models():
    assert deprit.models.attitude().name == "attitude"
    assert deprit.models.pendulum().name == "pendulum"
    d = deprit.models.duffing()
    assert d.name == "duffing"
    assert d.pairs == [("theta", "J")]
    assert d.parameters == ["beta"]
    assert d.plan == ["theta"]


def test_load_model_is_the_shipped_file(source_dir):
    m = deprit.load_model(source_dir / "models" / "pendulum.toml")
    assert m.text == deprit.models.pendulum().text


def test_order4_equals_the_checked_in_theory(attitude4, source_dir):
    path = source_dir / "series" / "order-4" / "theory.json"
    with open(path, encoding="utf-8") as f:
        raw = json.load(f)
    loaded = deprit.load_theory(path)
    assert attitude4.names() == list(raw["series"].keys()) == loaded.names()
    for name in attitude4.names():
        expected = terms_of_json(raw["series"][name])
        assert list(attitude4[name]) == expected, name
        assert loaded[name] == attitude4[name]
    assert attitude4.order == loaded.order == 4
    assert attitude4.gauge == loaded.gauge == "zero-mean"
    assert loaded.model.name == "attitude"


def test_terms_equal_deprit_show_json(cli, tmp_path, duffing4, source_dir):
    out = tmp_path / "duffing-4"
    subprocess.run([cli, "--quiet", "generate", "--model", str(source_dir / "models" / "duffing.toml"),
                    "--order", "4", "--out", str(out)], check=True)
    with open(out / "theory.json", encoding="utf-8") as f:
        raw = json.load(f)
    assert duffing4.names() == list(raw["series"].keys())
    for name in duffing4.names():
        assert list(duffing4[name]) == terms_of_json(raw["series"][name]), name
    term = list(duffing4["K1_1"])[0]
    assert isinstance(term[0], fractions.Fraction)
    assert term[2] in ("cos", "sin")


def test_save_and_load(tmp_path, duffing4):
    path = tmp_path / "theory.json"
    duffing4.save(path)
    back = deprit.load_theory(path)
    assert back.names() == duffing4.names()
    for name in back.names():
        assert back[name] == duffing4[name]
    assert back.model.text == duffing4.model.text
    assert back.order == 4


def test_latex_document(tmp_path, duffing4):
    path = tmp_path / "theory.tex"
    duffing4.latex(path)
    text = path.read_text(encoding="utf-8")
    assert text.startswith("\\documentclass") or "\\begin{document}" in text
    assert "\\end{document}" in text
    assert duffing4.latex() == text
    assert "=" in duffing4.latex_equation("K1_2")


def test_unknown_series_is_key_error(duffing4):
    with pytest.raises(KeyError):
        duffing4["K9_9"]
    assert "K1_2" in duffing4
    assert "nope" not in duffing4


def test_progress_callback_and_stderr(capsys):
    seen = []
    deprit.generate(deprit.models.duffing(), 3, progress=lambda *a: seen.append(a))
    assert [(s, m) for s, m, _, _ in seen] == [(1, 1), (1, 2), (1, 3)]
    assert all(isinstance(t, int) and isinstance(sec, float) for _, _, t, sec in seen)
    deprit.generate(deprit.models.duffing(), 2)
    err = capsys.readouterr().err
    assert "deprit: stage 1 (theta), order 2: " in err
    deprit.generate(deprit.models.duffing(), 2, progress=False)
    assert capsys.readouterr().err == ""


def test_exception_of_the_callback_stops_the_computation():
    calls = []

    def stop(stage, order, terms, seconds):
        calls.append(order)
        raise RuntimeError("stop here")
    with pytest.raises(RuntimeError, match="stop here"):
        deprit.generate(deprit.models.pendulum(), 8, progress=stop)
    assert calls == [1]


def test_ctrl_c_is_keyboard_interrupt():
    import signal

    def interrupt(stage, order, terms, seconds):
        if order == 2:
            signal.raise_signal(signal.SIGINT)
    with pytest.raises(KeyboardInterrupt):
        deprit.generate(deprit.models.pendulum(), 8, progress=interrupt)
    # The module still works afterwards.
    assert deprit.generate(deprit.models.duffing(), 2, progress=False).order == 2


def test_ctrl_c_during_the_transformation_equations():
    # The transformation triangles report no progress: the interrupt is seen between their
    # orders, not when generate returns. A SIGINT sent to the main thread 0.1 s into them
    # (order 12: about 2 s on the project's host) must stop them well before they end.
    import signal
    import threading
    import time

    model, order = deprit.models.attitude(), 12
    marks = []

    def last_report(stage, m, terms, seconds):
        marks.append(time.perf_counter())
    deprit.generate(model, order, progress=last_report)
    full = time.perf_counter() - marks[-1]

    sent = []

    def interrupt_in_transformations(stage, m, terms, seconds):
        if stage == 2 and m == order:
            main = threading.main_thread().ident

            def send():
                sent.append(time.perf_counter())
                signal.pthread_kill(main, signal.SIGINT)
            threading.Timer(0.1, send).start()
    with pytest.raises(KeyboardInterrupt):
        deprit.generate(model, order, progress=interrupt_in_transformations)
    stopped = time.perf_counter()
    assert sent, "the interrupt came before the transformations"
    assert stopped - sent[0] < 0.5 * full, (stopped - sent[0], full)
    assert deprit.generate(deprit.models.duffing(), 2, progress=False).order == 2


def test_bad_input_raises_value_and_os_errors(tmp_path):
    with pytest.raises(ValueError, match="gauge"):
        deprit.generate(deprit.models.duffing(), 2, gauge="nope", progress=False)
    with pytest.raises(ValueError):
        deprit.generate(deprit.models.duffing(), 0, progress=False)
    with pytest.raises(ValueError):
        deprit.generate(deprit.models.pendulum(), 17, progress=False)
    with pytest.raises(OSError):
        deprit.load_model(tmp_path / "missing.toml")
    with pytest.raises(OSError):
        deprit.load_theory(tmp_path / "missing.json")
    bad = tmp_path / "bad.toml"
    bad.write_text('format = "deprit-model-1"\nname = 3\n')
    with pytest.raises(ValueError, match="bad.toml:"):
        deprit.load_model(bad)
    bad_json = tmp_path / "bad.json"
    bad_json.write_text('{"format": "deprit-series-1", ')
    with pytest.raises(ValueError, match="bad.json:"):
        deprit.load_theory(bad_json)
    with pytest.raises(OSError):
        deprit.generate(str(tmp_path / "missing.toml"), 2)
    with pytest.raises(TypeError):
        deprit.generate(42, 2)
