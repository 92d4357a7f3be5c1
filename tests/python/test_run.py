"""roughgas.run, read and ensemble against the CLI: the arrays of a run equal, bit for bit, what
`roughgas run` writes for the same scenario; an ensemble's mean and standard error are those of
its realizations' runs; the engines run with the GIL released."""
import threading
import time

import h5py
import numpy as np
import pytest

import roughgas
from conftest import DROP57, SHORT, cli, set_args

# Every observable of the H5MD file beside the name of its array in the result.
OBSERVABLES = ["translational_energy", "rotational_energy", "translational_energy_components",
               "rotational_energy_components", "collisions_particle", "collisions_wall", "sonine_a20", "sonine_a02",
               "sonine_a11", "drive_work", "dissipated_energy"]


def same_bits(a, b):
    a, b = np.asarray(a), np.asarray(b)
    return a.shape == b.shape and a.dtype == b.dtype and a.tobytes() == b.tobytes()


def assert_equals_file(result, path):
    with h5py.File(path) as f:
        obs = f["observables"]
        assert same_bits(result.time, obs["translational_energy/time"][()])
        assert same_bits(result.step, obs["translational_energy/step"][()])
        for name in OBSERVABLES:
            if name in obs:
                assert same_bits(getattr(result, name), obs[name + "/value"][()]), name
            else:
                assert getattr(result, name).size == 0, name
        if result.histograms is not None:
            for name in ["velocity", "angular_velocity"]:
                group = obs[name + "_histogram"]
                assert same_bits(getattr(result.histograms, name + "_density"), group["value"][()]), name
                assert same_bits(result.histograms.bin_edges, group["bin_edges"][()]), name
                assert same_bits(result.histograms.time, group["time"][()]), name
        if result.snapshots is not None:
            for name in ["position", "velocity", "angular_velocity"]:
                group = f["particles/all/" + name]
                assert same_bits(getattr(result.snapshots, name), group["value"][()]), name
                assert same_bits(result.snapshots.time, group["time"][()]), name
                assert same_bits(result.snapshots.step, group["step"][()]), name
        assert (result.collisions is not None) == ("collisions" in f)
        if result.collisions is not None:
            for name in ["time", "first", "second"]:
                assert same_bits(getattr(result.collisions, name), f["collisions/" + name][()]), name


@pytest.mark.parametrize("model,overrides", [
    ("edmd", {}),
    ("theory", {}),
    ("dem", {"run.duration": 0.05, "particles.count": 20, "output.histogram_times": [0.0, 0.05]}),
])
def test_run_equals_the_clis_file(tmp_path, model, overrides):
    settings = {**SHORT, **overrides}
    out = tmp_path / f"{model}.h5"
    cli("run", "-q", "--model", model, "--realization", 1, DROP57, *set_args(settings), "-o", out)
    result = roughgas.run(roughgas.Scenario.load(DROP57, set=settings), model=model, realization=1)
    assert result.time.size == 20
    assert_equals_file(result, out)
    assert_equals_file(roughgas.read(out), out)
    assert roughgas.read(out).model == model
    if model != "theory":
        assert result.snapshots.position.shape == (2, settings.get("particles.count", 57), 3)
        assert same_bits(result.collision_intervals, intervals_of_the_log(roughgas.read(out).collisions))


def intervals_of_the_log(log):
    """Each particle's times between its consecutive collisions (a wall's too), in the log's order."""
    last, out = {}, []
    for t, first, second in zip(log.time, log.first, log.second):
        for p in (first, second) if second >= 0 else (first,):
            if p in last:
                out.append(t - last[p])
            last[p] = t
    return np.array(out)


def test_read_gives_an_ensemble_files_means_and_standard_errors(tmp_path):
    out = tmp_path / "ensemble.h5"
    cli("ensemble", "-q", "--model", "edmd", "--realizations", 3, DROP57, *set_args(SHORT), "-o", out)
    s = roughgas.Scenario.load(DROP57, set=SHORT)
    ens, f = roughgas.ensemble(s, "edmd", realizations=3), roughgas.read(out)
    assert f.realizations == 3 and f.model == "edmd"
    assert same_bits(f.time, ens.time)
    for name in ["translational_energy", "rotational_energy", "collisions_particle", "collisions_wall"]:
        assert same_bits(getattr(f, name), ens.mean[name]), name
        assert same_bits(f.standard_error[name], ens.standard_error[name]), name
    assert same_bits(f.translational_energy_components[:, 0], ens.mean["translational_energy_x"])
    assert f.standard_error["rotational_energy_components"].shape == (20, 3)


def test_read_names_what_it_reads(tmp_path):
    cli("compare", "-q", DROP57, "--models", "theory", *set_args(SHORT), "-o", tmp_path)
    with pytest.raises(roughgas.InputError, match="reads the files of `roughgas run` and `roughgas ensemble`"):
        roughgas.read(tmp_path / "results.h5")


def test_arrays_own_the_library_memory():
    result = roughgas.run(roughgas.Scenario.load(DROP57, set=SHORT), model="edmd")
    e = result.translational_energy
    assert e.base is not None and not e.flags.owndata  # a view over the moved vector
    assert result.translational_energy_components.shape == (20, 3)
    # The components sum to the total (the recorder's definition, J per particle).
    assert np.allclose(result.translational_energy_components.sum(axis=1), e, rtol=1e-12)


def test_ensemble_is_the_mean_of_its_runs():
    s = roughgas.Scenario.load(DROP57, set=SHORT)
    ens = roughgas.ensemble(s, "edmd", realizations=3)
    runs = np.array([roughgas.run(s, model="edmd", realization=k).translational_energy for k in range(3)])
    assert ens.realizations == 3
    assert same_bits(ens.time, roughgas.run(s, model="edmd").time)
    assert np.allclose(ens.mean["translational_energy"], runs.mean(axis=0), rtol=1e-13, atol=0)
    # The library sums squares (cancellation near t = 0, where the runs agree): to 1e-8 of E0.
    assert np.allclose(ens.standard_error["translational_energy"], runs.std(axis=0, ddof=1) / np.sqrt(3),
                       rtol=1e-6, atol=1e-8 * runs[0, 0])


def test_runs_release_the_gil():
    # A DEM run of about 0.3 s (drop57, 10 s); this thread wakes every 2 ms meanwhile.
    s = roughgas.Scenario.load(DROP57, set={**SHORT, "run.duration": 10.0, "output.histogram_times": []})
    took = []
    worker = threading.Thread(target=lambda: took.append(timed(lambda: roughgas.run(s, model="dem"))))
    stamps = [time.perf_counter()]
    worker.start()
    while worker.is_alive():
        time.sleep(0.002)
        stamps.append(time.perf_counter())
    worker.join()
    # A held GIL would stop this loop for the whole run.
    assert took[0] > 0.05
    assert max(np.diff(stamps)) < took[0] / 2


def timed(call):
    start = time.perf_counter()
    call()
    return time.perf_counter() - start


def test_runs_in_threads_are_the_serial_runs():
    s = roughgas.Scenario.load(DROP57, set={**SHORT, "run.duration": 3.0, "output.histogram_times": []})
    serial = [roughgas.run(s, model="edmd", realization=k).translational_energy for k in range(4)]
    threaded = [None] * 4

    def one(k):
        threaded[k] = roughgas.run(s, model="edmd", realization=k).translational_energy

    workers = [threading.Thread(target=one, args=(k,)) for k in range(4)]
    for w in workers:
        w.start()
    for w in workers:
        w.join()
    assert all(same_bits(a, b) for a, b in zip(serial, threaded))
