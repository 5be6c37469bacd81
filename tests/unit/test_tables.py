"""CSV tables at a restart: rows after the checkpoint and a row cut short by a crash are
dropped; balance.csv widens to more ranks."""

from parsph.io.tables import Table, truncate_after, widen_faces


def test_rows_after_the_checkpoint_and_a_cut_row_are_dropped(tmp_path):
    path = tmp_path / "probes.csv"
    path.write_text("time [s],H1 [m]\n0.1,1\n0.2,2\n0.3000000001,3\n0.4,4\n0.5,5\n0.6,")
    t = Table(path, ["time [s]", "H1 [m]"], True, append=True, until=(0, 0.3000000001))
    t.row([0.35, 3.5])
    t.close()
    print(path.read_text())
    assert t.dropped == 3
    assert path.read_text() == "time [s],H1 [m]\n0.1,1\n0.2,2\n0.3000000001,3\n0.35,3.5\n"
    # a row cut in the middle of a number ends the table there
    path.write_text("time [s],H1 [m]\n0.1,1\n0.2,2\n0.")
    assert truncate_after(path, 0, 1.0) == 1
    assert path.read_text().splitlines() == ["time [s],H1 [m]", "0.1,1", "0.2,2"]


def test_balance_table_widens_to_more_ranks(tmp_path):
    path = tmp_path / "balance.csv"
    path.write_text("step,time [s],imbalance [-],face0 [m],face1 [m],face2 [m]\n20,0.1,1.0,0,1,2\n")
    widen_faces(path, 4)
    assert path.read_text().splitlines() == [
        "step,time [s],imbalance [-],face0 [m],face1 [m],face2 [m],face3 [m]", "20,0.1,1.0,0,1,2,"]
