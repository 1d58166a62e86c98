"""Lean results: only the columns asked for, each in its own dtype, the reasons as a
categorical; DataFrames that keep their input; tables evaluated batch by batch."""

import numpy as np
import pandas as pd
import pyarrow.parquet as pq
import pytest

import cablestab

NAMES = [c[0] for c in cablestab.COLUMNS]


def mixed_poses(n, seed=11):
    """Random poses with every kind of row: feasible, infeasible, unstable, too fast."""
    rng = np.random.default_rng(seed)
    poses = np.zeros((n, 12))
    poses[:, 0] = rng.uniform(-5.0, 105.0, n)
    poses[:, 1] = rng.uniform(-5.0, 95.0, n)
    poses[:, 2] = rng.uniform(0.0, 24.0, n)
    poses[:, 3:6] = rng.normal(0.0, 4.0, (n, 3))
    poses[:, 6:9] = rng.normal(0.0, 0.5, (n, 3))
    poses[:, 9:12] = rng.normal(0.0, 50.0, (n, 3))
    return poses


def same_bits(a, b):
    a, b = np.asarray(a), np.asarray(b)
    assert a.dtype == b.dtype and a.shape == b.shape
    if a.dtype == np.float64:
        return np.array_equal(a.view(np.uint64), b.view(np.uint64))
    return np.array_equal(a, b)


def test_the_columns_asked_for_are_those_of_the_whole_record(spiral):
    _, poses, _ = spiral
    whole = cablestab.evaluate(None, poses)
    asked = ["omega_d", "reason", "feasible", "T3", "weakest_cable"]
    lean = cablestab.evaluate(None, poses, columns=asked)
    assert list(lean) == asked
    for name in asked:
        if name == "reason":
            assert list(lean[name]) == list(whole[name])
        else:
            assert same_bits(lean[name], whole[name]), name


def test_dtypes_flags_bool_counts_int_reason_categorical():
    result = cablestab.evaluate(None, mixed_poses(3000))
    for name, _, kind, _ in cablestab.COLUMNS:
        expected = {"flag": np.bool_, "count": np.int64, "real": np.float64}[kind]
        assert result[name].dtype == expected, name
    reason = result["reason"]
    assert isinstance(reason, pd.Categorical)
    # A small table of distinct texts: "" (nothing zeroed or clamped) is one of them.
    assert "" in list(reason.categories)
    assert len(reason.categories) == len(set(reason.categories)) < len(reason)
    assert (reason == "").sum() == (result["feasible"] & result["stable"] & ~result["speed_exceeded"]).sum()
    assert set(result["weakest_cable"][result["feasible"]]) <= {1, 2, 3, 4}


def test_frame_keeps_the_input_columns_and_its_index(spiral):
    times, poses, _ = spiral
    frame = pd.DataFrame(poses, columns=cablestab.MOTION_COLUMNS)
    frame.insert(0, "t", times)
    frame["label"] = "spiral"
    frame.index = frame.index * 2 + 7
    out = cablestab.evaluate(None, frame, frame=True, columns=["T1", "stable", "reason"])
    assert list(out.columns) == list(frame.columns) + ["T1", "stable", "reason"]
    assert (out.index == frame.index).all()
    pd.testing.assert_frame_equal(out[frame.columns], frame)
    bare = cablestab.evaluate(None, frame, frame=True, keep_input=False, columns=["T1"])
    assert list(bare.columns) == ["T1"]
    from_array = cablestab.evaluate(None, poses[:10], frame=True, columns=["T1"])
    assert list(from_array.columns) == cablestab.MOTION_COLUMNS + ["T1"]
    clash = frame.assign(T1=0.0)
    with pytest.raises(cablestab.InputError) as error:
        cablestab.evaluate(None, clash, frame=True)
    assert error.value.field == "poses" and "T1" in str(error.value)


def test_dtypes_survive_a_parquet_round_trip(tmp_path):
    poses = pd.DataFrame(mixed_poses(2000), columns=cablestab.POSE_COLUMNS)
    out = cablestab.evaluate(None, poses, frame=True)
    out.to_parquet(tmp_path / "out.parquet")
    back = pd.read_parquet(tmp_path / "out.parquet")
    pd.testing.assert_frame_equal(back, out)
    assert isinstance(back["reason"].dtype, pd.CategoricalDtype)
    assert back["feasible"].dtype == np.bool_ and back["weakest_cable"].dtype == np.int64


@pytest.mark.parametrize("sizes", [[5000], [1, 1023, 1025, 2951], [700] * 7 + [100], [3000, 0, 2000]])
def test_a_table_in_batches_gives_the_bits_of_the_whole(sizes):
    poses = mixed_poses(sum(sizes), seed=2)
    whole = cablestab.evaluate(None, poses, frame=True, keep_input=False)
    cuts = np.cumsum([0] + sizes)
    batches = [poses[a:b] for a, b in zip(cuts[:-1], cuts[1:])]
    parts = list(cablestab.evaluate_batches(None, batches, keep_input=False))
    assert all(len(p) % cablestab.CHUNK == 0 for p in parts[:-1])
    joined = pd.concat(parts, ignore_index=True)
    for name in NAMES:
        assert same_bits(joined[name].to_numpy(), whole[name].to_numpy()), name
    assert list(joined["reason"].astype(str)) == list(whole["reason"].astype(str))


def test_a_bad_row_in_a_later_batch_is_named_by_its_row_in_the_whole_table():
    poses = mixed_poses(3000)
    poses[2500, 4] = np.nan
    batches = [poses[:1000], poses[1000:2000], poses[2000:]]
    results = cablestab.evaluate_batches(None, batches)
    assert len(next(results)) == 1024 and len(next(results)) == 1024
    with pytest.raises(cablestab.InputError) as error:
        next(results)
    assert error.value.field == "poses[2500].vy"


def test_parquet_in_parquet_out(tmp_path):
    poses = pd.DataFrame(mixed_poses(5000, seed=9), columns=cablestab.POSE_COLUMNS)
    poses.insert(0, "id", np.arange(5000, dtype=np.int64) * 3)
    source, target = tmp_path / "poses.parquet", tmp_path / "out.parquet"
    poses.to_parquet(source, row_group_size=1700)
    columns = ["feasible", "omega_d", "TB2", "reason"]
    rows = cablestab.evaluate_parquet(None, source, target, columns=columns, batch_rows=999)
    assert rows == 5000
    back = pd.read_parquet(target)
    expected = cablestab.evaluate(None, poses, frame=True, columns=columns)
    assert list(back.columns) == list(expected.columns)
    for name in back.columns:
        if name != "reason":
            assert same_bits(back[name].to_numpy(), expected[name].to_numpy()), name
    assert list(back["reason"].astype(str)) == list(expected["reason"].astype(str))
    assert pq.ParquetFile(target).metadata.num_rows == 5000


def test_a_bad_row_leaves_no_parquet_half_written(tmp_path):
    poses = pd.DataFrame(mixed_poses(4000), columns=cablestab.POSE_COLUMNS)
    poses.loc[3500, "fez"] = np.inf
    source, target = tmp_path / "poses.parquet", tmp_path / "out.parquet"
    poses.to_parquet(source)
    with pytest.raises(cablestab.InputError) as error:
        cablestab.evaluate_parquet(None, source, target, batch_rows=1024)
    assert error.value.field == "poses[3500].fez"
    assert list(tmp_path.iterdir()) == [source]
    with pytest.raises(cablestab.InputError) as error:
        cablestab.evaluate_parquet(None, source, target, columns=["T9"])
    assert error.value.field == "columns"
    assert list(tmp_path.iterdir()) == [source]


def test_without_pandas_the_reasons_are_an_object_array_of_the_same_texts(monkeypatch):
    poses = mixed_poses(500, seed=4)
    with_pandas = cablestab.evaluate(None, poses, columns=["reason"])["reason"]
    monkeypatch.setitem(__import__("sys").modules, "pandas", None)
    plain = cablestab.evaluate(None, poses, columns=["reason"])["reason"]
    assert isinstance(plain, np.ndarray) and plain.dtype == object
    assert list(plain) == list(with_pandas)
