"""The progress line of a long run (parsph.runner.progress_line): the share of the whole run,
and a rate and an ETA from the last interval only."""

from parsph.runner import progress_line


def test_the_eta_comes_from_the_last_interval():
    # a restarted run at 2 of 8 simulated seconds; the last interval took 100 s of wall time
    # for 0.25 simulated seconds (2,450 steps): 6 s left take 2,400 s, whatever came before
    line = progress_line(2.0, 8.0, 19_600, 1.02e-4, 2_450, 0.25, 100.0)
    print(line)
    assert line.startswith("t = 2 s (25.0%)  step 19600  dt = 0.000102 s")
    assert "24.5 steps/s" in line and line.endswith("ETA 0:40:00")


def test_no_simulated_time_yet_has_no_eta():
    line = progress_line(0.0, 1.0, 0, 1e-4, 0, 0.0, 30.0)
    assert line.endswith("0.0 steps/s  ETA ?")
