"""Debug logging: informational messages only when asked for, refusals always."""

OK = 0


def events(s):
    return [m for m in s.messages if m[0] == OK]


def test_no_events_without_debug_logging(make_slave):
    s = make_slave(loggingOn=False)
    s.start()
    assert events(s) == []


def test_events_with_debug_logging(make_slave):
    s = make_slave(loggingOn=True)
    s.start()  # the model reports its initial equilibrium
    assert events(s) and all(cat == "logEvents" for _, cat, _ in events(s))


def test_categories_select_events(make_slave):
    s = make_slave(loggingOn=True)
    s.setDebugLogging(True, ["logStatusError"])
    s.start()
    assert events(s) == []
    s.reset()  # back to the logging of fmi2Instantiate
    s.start()
    assert events(s)


WARNING = 1


def warnings_of(s):
    return [text for status, cat, text in s.messages if status == WARNING]


def start_with(s, vr, integers, reals=None):
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    s.setInteger([vr[k] for k in integers], list(integers.values()))
    if reals:
        s.setReal([vr[k] for k in reals], list(reals.values()))
    return s.exitInitializationMode()


def test_ignored_penstock_and_waterway_are_warned(make_slave, vr):
    """Hygov carries its own waterway: the penstock and waterway settings
    have no effect, and the user who set them is told (without debug
    logging: a warning is always logged)."""
    s = make_slave(loggingOn=False)
    status = start_with(s, vr, {"turbine_model": 3, "penstock_model": 3, "tanh_order": 4},
                        {"C_s": 0.2, "T_w": 1.5})
    assert status == WARNING
    w = warnings_of(s)
    named = sorted(text.split(" = ")[0].split(": ")[-1] for text in w)
    assert named == ["C_s", "penstock_model", "tanh_order"]  # T_w is Hygov's own
    assert all("fmi2ExitInitializationMode" in text and "no effect" in text for text in w)
    assert all(cat == "logStatusWarning" for st, cat, _ in s.messages if st == WARNING)
    assert any("C_s = 0.2" in text and "own waterway" in text for text in w)
    s.doStep(0.0, 0.01)  # a warning, not a refusal


def test_tanh_order_without_lumped_tanh_is_warned(make_model, vr):
    m = make_model()
    status = start_with(m, vr, {"penstock_model": 1, "tanh_order": 5})
    assert status == WARNING
    w = warnings_of(m)
    assert len(w) == 1 and "tanh_order = 5" in w[0] and "lumped tanh" in w[0]


def test_models_that_use_everything_set_give_no_warning(make_slave, vr):
    s = make_slave()
    status = start_with(s, vr, {"turbine_model": 1, "penstock_model": 3, "tanh_order": 4},
                        {"C_s": 0.2, "T_e": 0.2, "sigma": 0.3})
    assert status == 0 and warnings_of(s) == []


def test_ieee_and_external_shaft_warnings(make_slave, vr):
    s = make_slave()
    start_with(s, vr, {"turbine_model": 2, "shaft_model": 2}, {"T_wt": 1.0, "T_a": 5.0,
                                                                "A_t": 1.1})
    named = sorted(text.split(" = ")[0].split(": ")[-1] for text in warnings_of(s))
    assert named == ["T_a", "T_wt"]


def test_simulate_fmu_reports_the_warning_through_its_logger(fmu_path):
    """Through FMPy's high-level API and its logger callback."""
    from fmpy import simulate_fmu

    seen = []

    def logger(_env, _name, status, category, message):
        seen.append((status, category.decode(), message.decode()))

    simulate_fmu(fmu_path, stop_time=1.0, start_values={"turbine_model": 4, "f_p2": 0.03},
                 logger=logger)
    assert [(st, cat) for st, cat, _ in seen] == [(WARNING, "logStatusWarning")]
    assert "f_p2 = 0.03" in seen[0][2]
