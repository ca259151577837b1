"""Tests of cloudsig.data.io: PLY round trips, loaders, validation, ids and dataset scanning."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from cloudsig.data.io import (
    PointCloud,
    load_geometry,
    object_id_from_path,
    read_ply_comments,
    read_ply_mesh,
    read_ply_points,
    scan_dataset,
    validate_mesh,
    validate_points,
    write_ply_mesh,
    write_ply_points,
)
from cloudsig.data.mesh import Mesh
from cloudsig.errors import BadInputError, ConfigError

DATA = Path(__file__).parent / "data"
#: The shared ModelNet10 point clouds, beside the repository (``../shared``) when present.
MODELNET = Path(__file__).resolve().parents[2] / "shared" / "datasets" / "modelnet10-pcd1024"


def tetra_mesh() -> Mesh:
    vertices = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], dtype=float)
    faces = np.array([[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]])
    return Mesh(vertices, faces)


# ---------------------------------------------------------------- PLY


def test_ply_points_round_trip_is_exact(tmp_path: Path) -> None:
    rng = np.random.default_rng(0)
    points = rng.normal(size=(1000, 3)) * np.array([1e-7, 1.0, 1e6])
    points[0] = [np.pi, -0.0, 1e-300]
    path = tmp_path / "cloud.ply"
    write_ply_points(path, points)
    back = read_ply_points(path)
    assert back.dtype == np.float64 and back.shape == (1000, 3)
    assert np.array_equal(back, points)
    assert isinstance(load_geometry(path), PointCloud)
    assert not list(tmp_path.glob(".*tmp"))  # atomic write left no temp file


def test_ply_comments_carry_provenance_and_leave_points_unchanged(tmp_path: Path) -> None:
    points = np.random.default_rng(1).normal(size=(50, 3))
    path = tmp_path / "cloud.ply"
    provenance = 'cloudsig {"code":{"git":"abc"},"stage":"cloud"}'
    write_ply_points(path, points, comments=[provenance])
    assert read_ply_comments(path) == ["written by cloudsig", provenance]
    assert np.array_equal(read_ply_points(path), points)
    assert np.array_equal(np.asarray(load_geometry(path).points), points)
    with pytest.raises(ValueError, match="one line"):
        write_ply_points(tmp_path / "bad.ply", points, comments=["two\nlines"])
    assert not (tmp_path / "bad.ply").exists()


def test_ply_mesh_round_trip_is_exact(tmp_path: Path) -> None:
    mesh = tetra_mesh().transformed(translation=np.array([0.1, 0.2, 0.3]))
    path = tmp_path / "mesh.ply"
    write_ply_mesh(path, mesh)
    back = read_ply_mesh(path)
    assert np.array_equal(back.vertices, mesh.vertices)
    assert np.array_equal(back.faces, mesh.faces)
    loaded = load_geometry(path)
    assert isinstance(loaded, Mesh) and np.array_equal(loaded.faces, mesh.faces)
    assert np.array_equal(read_ply_points(path), mesh.vertices)


def test_truncated_ply_names_file_and_counts(tmp_path: Path) -> None:
    path = tmp_path / "short.ply"
    write_ply_points(path, np.zeros((100, 3)))
    data = path.read_bytes()
    path.write_bytes(data[: len(data) - 50 * 24])
    with pytest.raises(BadInputError) as info:
        read_ply_points(path)
    assert str(path) in str(info.value)
    assert "truncated: header declares 100 vertices, file holds 50" in str(info.value)
    with pytest.raises(BadInputError, match="truncated"):
        load_geometry(path)


def test_ascii_ply_is_read_without_open3d(tmp_path: Path) -> None:
    path = tmp_path / "ascii.ply"
    header = "ply\nformat ascii 1.0\nelement vertex 4\n"
    header += "property float x\nproperty float y\nproperty float z\n"
    header += "element face 4\nproperty list uchar int vertex_indices\nend_header\n"
    body = "0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n"
    path.write_text(header + body)
    mesh = load_geometry(path)
    assert isinstance(mesh, Mesh) and mesh.faces.shape == (4, 3)
    assert mesh.area() == pytest.approx(tetra_mesh().area())


def test_binary_ply_from_open3d_read_without_open3d(tmp_path: Path) -> None:
    import open3d as o3d

    sphere = o3d.geometry.TriangleMesh.create_sphere(0.5, 10)
    sphere.compute_vertex_normals()  # extra float properties our reader must skip
    path = tmp_path / "o3d.ply"
    o3d.io.write_triangle_mesh(str(path), sphere, write_ascii=False)
    mesh = read_ply_mesh(path)
    assert np.allclose(mesh.vertices, np.asarray(sphere.vertices), atol=1e-6)
    assert np.array_equal(mesh.faces, np.asarray(sphere.triangles))


# ---------------------------------------------------------------- bad inputs


@pytest.mark.parametrize("ext", [".ply", ".off", ".obj", ".stl", ".pcd", ".xyz", ".npy"])
def test_garbage_bytes_name_the_file(tmp_path: Path, ext: str) -> None:
    path = tmp_path / f"garbage{ext}"
    path.write_bytes(np.random.default_rng(1).bytes(2000))
    with pytest.raises(BadInputError) as info:
        load_geometry(path)
    assert str(path) in str(info.value)


@pytest.mark.parametrize("ext", [".ply", ".off", ".obj", ".pcd", ".xyz", ".npy"])
def test_empty_file(tmp_path: Path, ext: str) -> None:
    path = tmp_path / f"empty{ext}"
    path.write_bytes(b"")
    with pytest.raises(BadInputError, match="empty file"):
        load_geometry(path)


def test_missing_file_and_unknown_extension(tmp_path: Path) -> None:
    with pytest.raises(BadInputError, match="file not found"):
        load_geometry(tmp_path / "nothing.off")
    odd = tmp_path / "thing.abc"
    odd.write_text("1 2 3")
    with pytest.raises(BadInputError, match="unsupported file extension"):
        load_geometry(odd)


def test_nan_coordinates(tmp_path: Path) -> None:
    points = np.random.default_rng(2).normal(size=(10, 3))
    points[3, 1] = np.nan
    path = tmp_path / "nan.npy"
    np.save(path, points)
    with pytest.raises(BadInputError, match="NaN or infinite"):
        load_geometry(path)
    vertices = tetra_mesh().vertices.copy()
    vertices[2, 0] = np.inf
    mesh = Mesh(vertices, tetra_mesh().faces)
    with pytest.raises(BadInputError, match="NaN or infinite"):
        validate_mesh(mesh, "m.off")


def test_mesh_without_faces(tmp_path: Path) -> None:
    path = tmp_path / "nofaces.off"
    path.write_text("OFF\n4 0 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n")
    with pytest.raises(BadInputError, match="no faces"):
        load_geometry(path)


def test_face_index_out_of_range() -> None:
    mesh = Mesh(tetra_mesh().vertices, np.array([[0, 1, 4]]))
    with pytest.raises(BadInputError, match="out of range"):
        validate_mesh(mesh, "bad.off")


def test_zero_area(tmp_path: Path) -> None:
    path = tmp_path / "flat.off"
    path.write_text("OFF\n4 2 0\n0 0 0\n1 0 0\n2 0 0\n3 0 0\n3 0 1 2\n3 1 2 3\n")
    with pytest.raises(BadInputError, match="zero total surface area"):
        load_geometry(path)


def test_fewer_than_four_distinct_points(tmp_path: Path) -> None:
    path = tmp_path / "few.xyz"
    path.write_text("0 0 0\n1 0 0\n0 1 0\n1 0 0\n0 0 0\n")
    with pytest.raises(BadInputError, match="fewer than 4 distinct"):
        load_geometry(path)
    validate_points(np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1.0]]), "ok")
    with pytest.raises(BadInputError, match="empty"):
        validate_points(np.zeros((0, 3)), "e")


# ---------------------------------------------------------------- formats


def test_modelnet_off_quirk_fixture() -> None:
    mesh = load_geometry(DATA / "modelnet_quirk_cube.off")
    assert isinstance(mesh, Mesh)
    assert mesh.vertices.shape == (8, 3) and mesh.faces.shape == (12, 3)  # quads fan-triangulated
    assert mesh.area() == pytest.approx(6.0)


def test_off_counts_glued_triangles_and_colours(tmp_path: Path) -> None:
    path = tmp_path / "glued.off"
    path.write_text("OFF4 4 0\n0 0 0 255 0 0\n1 0 0 255 0 0\n0 1 0 255 0 0\n0 0 1 255 0 0\n"
                    "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n")  # fmt: skip
    mesh = load_geometry(path, units="cm")
    assert np.allclose(mesh.vertices, tetra_mesh().vertices * 0.01)
    assert np.array_equal(mesh.faces, tetra_mesh().faces)


def test_xyz_and_npy(tmp_path: Path) -> None:
    xyz = tmp_path / "c.xyz"
    xyz.write_text("# x y z intensity\n0 0 0 7\n1 0 0 7\n\n0 1 0 7\n0 0 1 7\n")
    cloud = load_geometry(xyz)
    assert isinstance(cloud, PointCloud) and np.array_equal(cloud.points, tetra_mesh().vertices)
    npy = tmp_path / "c.npy"
    np.save(npy, np.column_stack([tetra_mesh().vertices, np.ones(4)]).astype(np.float32))
    assert np.array_equal(load_geometry(npy).points, tetra_mesh().vertices)
    np.save(npy, np.zeros((4, 2)))
    with pytest.raises(BadInputError, match="shape"):
        load_geometry(npy)


def test_ascii_pcd_drops_nan_rows() -> None:
    cloud = load_geometry(DATA / "tetra_ascii.pcd")
    assert np.array_equal(cloud.points, tetra_mesh().vertices)


def test_units_conversion(tmp_path: Path) -> None:
    path = tmp_path / "mm.npy"
    np.save(path, tetra_mesh().vertices * 1000.0)
    assert np.allclose(load_geometry(path, units="mm").points, tetra_mesh().vertices)
    assert np.allclose(load_geometry(path, units="m").points, tetra_mesh().vertices * 1000.0)
    with pytest.raises(ConfigError, match="m, cm, mm"):
        load_geometry(path, units="inch")


def test_io_import_does_not_load_open3d_or_scipy() -> None:
    code = "import sys, cloudsig.data.io, cloudsig.data.sampling; "
    code += "print('open3d' in sys.modules, 'scipy' in sys.modules)"
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True
    ).stdout
    assert out.split() == ["False", "False"]


# ---------------------------------------------------------------- ids and datasets


def test_object_id_from_path() -> None:
    assert object_id_from_path("chair/train/chair_0001.off") == "chair__chair_0001"
    assert object_id_from_path("chair/test/chair_0890.pcd") == "chair__chair_0890"
    assert object_id_from_path("wine glass/glass #3.v2.ply") == "wine_glass__glass__3_v2"
    assert object_id_from_path("a\\b\\c.off") == "a__b__c"  # Windows separators
    assert object_id_from_path("test/train/x.off") == "test__x"  # a class called "test" stays
    assert object_id_from_path(Path("sofa/sofa_0001.npy")) == "sofa__sofa_0001"


def test_object_id_non_utf8_is_safe_and_unique() -> None:
    latin1 = os.fsdecode(b"mug/caf\xe9.off")  # not valid UTF-8: surrogate-escaped str
    other = os.fsdecode(b"mug/caf\xe8.off")
    ida, idb = object_id_from_path(latin1), object_id_from_path(other)
    assert ida != idb
    for oid in (ida, idb, object_id_from_path("mug/café.off")):
        assert oid.startswith("mug__caf_") and oid.isascii()
        assert all(ch.isalnum() or ch == "_" for ch in oid)
    assert object_id_from_path(latin1) == ida  # stable


def test_scan_dataset_layouts(tmp_path: Path) -> None:
    layout = ["chair/train/a.off", "chair/test/b.off", "mug/m1.xyz", "mug/.hidden.off"]
    for rel in [*layout, "mug/notes.txt", "mug/other/x.off"]:
        (tmp_path / rel).parent.mkdir(parents=True, exist_ok=True)
        (tmp_path / rel).write_text("x")
    entries = scan_dataset(tmp_path)
    assert [(e.object_id, e.class_name, e.split) for e in entries] == [
        ("chair__b", "chair", "test"),
        ("chair__a", "chair", "train"),
        ("mug__m1", "mug", "all"),
    ]
    assert entries == scan_dataset(tmp_path)
    (tmp_path / "mug" / "m1.OFF").write_text("x")
    with pytest.raises(ConfigError, match="same object id"):
        scan_dataset(tmp_path)
    with pytest.raises(ConfigError, match="dataset.root"):
        scan_dataset(tmp_path / "missing")


@pytest.mark.skipif(not MODELNET.is_dir(), reason="ModelNet10 point clouds not available")
def test_scan_dataset_modelnet10() -> None:
    entries = scan_dataset(MODELNET)
    assert len(entries) == 4899
    assert len({e.class_name for e in entries}) == 10
    splits = [e.split for e in entries]
    assert splits.count("train") == 3991 and splits.count("test") == 908
    assert len({e.object_id for e in entries}) == 4899
    for entry in (entries[0], entries[-1]):
        cloud = load_geometry(entry.path)
        assert isinstance(cloud, PointCloud) and cloud.points.shape == (1024, 3)


# ---------------------------------------------------------------- our readers, against open3d's

def _open3d_meshes():
    import open3d as o3d

    sphere = o3d.geometry.TriangleMesh.create_sphere(0.5, 8)
    sphere.compute_vertex_normals()
    return {"sphere": sphere, "cylinder": o3d.geometry.TriangleMesh.create_cylinder(0.2, 0.7, 9, 3)}


@pytest.mark.parametrize("ext, options", [(".obj", {}), (".stl", {}), (".off", {}),
                                          (".ply", {"write_ascii": True}), (".ply", {"write_ascii": False})])
def test_mesh_readers_read_what_open3d_writes(tmp_path, ext, options):
    """The pure readers that replaced open3d's read the same surface (STL is corner soup: equal
    corners are merged, so only the surface is compared)."""
    import open3d as o3d

    for name, mesh in _open3d_meshes().items():
        mesh.compute_triangle_normals()
        path = tmp_path / f"{name}{ext}"
        o3d.io.write_triangle_mesh(str(path), mesh, **options)
        ours = load_geometry(path)
        expected = Mesh(np.asarray(mesh.vertices), np.asarray(mesh.triangles))
        assert isinstance(ours, Mesh) and len(ours.faces) == len(expected.faces)
        assert ours.area() == pytest.approx(expected.area(), rel=1e-5)
        if ext != ".stl":
            assert np.allclose(ours.vertices, expected.vertices, atol=1e-5)
            assert np.array_equal(ours.faces, expected.faces)


@pytest.mark.parametrize("options", [{"write_ascii": True}, {"write_ascii": False},
                                     {"write_ascii": False, "compressed": True}])
def test_pcd_reader_reads_what_open3d_writes(tmp_path, options):
    import open3d as o3d

    points = np.random.default_rng(3).normal(size=(2000, 3))
    path = tmp_path / "cloud.pcd"
    o3d.io.write_point_cloud(str(path), o3d.geometry.PointCloud(o3d.utility.Vector3dVector(points)), **options)
    ours = load_geometry(path).points
    assert np.allclose(ours, np.asarray(o3d.io.read_point_cloud(str(path)).points), atol=1e-6)
    assert np.allclose(ours, points, atol=1e-5 if options["write_ascii"] else 1e-6)


def test_polygon_faces_are_fan_triangulated_in_binary_ply_and_obj(tmp_path):
    from cloudsig.bench.fuzz import seed_files

    seeds = {p.name: p for p in seed_files(tmp_path)}
    ply, obj = load_geometry(seeds["mesh_polygons.ply"]), load_geometry(seeds["mesh.obj"])
    assert ply.faces[-2:].tolist() == [[0, 1, 4], [0, 4, 2]]  # the quad 0 1 4 2
    assert obj.faces[-2:].tolist() == [[4, 3, 2], [4, 2, 1]]  # "f -1 -2 -3 -4" after 5 vertices
    assert isinstance(load_geometry(seeds["points.obj"]), PointCloud)


def test_the_ply_that_crashed_open3d_is_a_clean_error():
    """A binary PLY with three face counts changed: open3d's reader died with SIGSEGV on it."""
    path = DATA / "open3d_segfault.ply"
    with pytest.raises(BadInputError, match="truncated: the faces run past the end of the file") as info:
        load_geometry(path)
    assert str(path) in str(info.value)


# ---------------------------------------------------------------- hostile sizes

def test_a_file_above_the_size_limit_is_refused_before_it_is_read(tmp_path):
    path = tmp_path / "big.ply"
    with open(path, "wb") as handle:  # a sparse file: no disk, 300 MB by its size
        handle.write(b"ply\nformat binary_little_endian 1.0\nelement vertex 25000000\n"
                     b"property double x\nproperty double y\nproperty double z\nend_header\n")
        handle.truncate(300 * 2**20)
    with pytest.raises(BadInputError, match=r"file too large: 300.0 MB, above the limit of 256.0 MB"):
        load_geometry(path)
    with pytest.raises(BadInputError, match="file too large: 3251 bytes, above the limit of 1000 bytes"):
        load_geometry(DATA / "open3d_segfault.ply", max_bytes=1000)


@pytest.mark.parametrize("declared", [10**9, 2**31 - 1, 2**64])
def test_a_huge_declared_count_is_an_error_without_allocating(tmp_path, declared):
    path = tmp_path / "huge.ply"
    with open(path, "wb") as handle:
        handle.write(f"ply\nformat binary_little_endian 1.0\nelement vertex {declared}\n"
                     "property float x\nproperty float y\nproperty float z\nend_header\n".encode())
        handle.truncate(20 * 2**20)  # sparse: 20 MB of zeros
    with pytest.raises(BadInputError, match=f"truncated: header declares {declared} vertices, file holds"):
        load_geometry(path)
    off = tmp_path / "huge.off"
    off.write_text(f"OFF\n{declared} 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n")
    with pytest.raises(BadInputError, match=f"truncated: header declares {declared} vertices"):
        load_geometry(off)


def test_many_one_vertex_faces_and_many_obj_groups_stay_bounded(tmp_path):
    off = tmp_path / "dots.off"
    off.write_text("OFF\n4 400000 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n" + "1 0\n" * 400_000)
    with pytest.raises(BadInputError, match="cannot parse as OFF: bad face line '1 0'"):
        load_geometry(off)
    obj = tmp_path / "groups.obj"
    obj.write_text("".join(f"g group{i}\n" for i in range(100_000))
                   + "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\nf 1 2 4\nf 1 3 4\nf 2 3 4\n")
    assert len(load_geometry(obj).faces) == 4


def test_huge_coordinates_say_they_are_too_large_not_degenerate(tmp_path):
    path = tmp_path / "big_coordinates.off"
    path.write_text("OFF\n4 4 0\n0 0 0\n1e308 0 0\n0 1e308 0\n0 0 1e308\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n")
    with pytest.raises(BadInputError, match=r"coordinates too large: \|coordinate\| up to 1e\+308 m"):
        load_geometry(path)


def test_a_ply_that_repeats_a_property_is_an_error(tmp_path):
    path = tmp_path / "repeat.ply"
    path.write_bytes(b"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
                     b"property float z\nproperty float z\nend_header\n0 0 0 0\n")
    with pytest.raises(BadInputError, match="element 'vertex' repeats property 'z'"):
        load_geometry(path)


def test_every_read_is_bounded_in_time_and_refuses_what_is_not_a_regular_file(tmp_path):
    """read_input_bytes stops a read that takes longer than its bound (checked between blocks),
    and refuses a FIFO on its descriptor without waiting for a writer."""
    from cloudsig.data.io.common import read_input_bytes

    path = tmp_path / "slow.xyz"
    path.write_bytes(b"0 0 0\n" * 1000)
    assert read_input_bytes(path) == path.read_bytes()
    with pytest.raises(BadInputError, match=r"slow\.xyz: reading took longer than 0 s; stopped after 6000 bytes"):
        read_input_bytes(path, max_seconds=0)
    with pytest.raises(BadInputError, match=r"file too large: 6000 bytes, above the limit of 100 bytes"):
        read_input_bytes(path, max_bytes=100)
    fifo = tmp_path / "pipe.xyz"
    os.mkfifo(fifo)
    with pytest.raises(BadInputError, match=r"pipe\.xyz: not a regular file: a named pipe \(FIFO\)$"):
        read_input_bytes(fifo)
    with pytest.raises(BadInputError, match=r"is a directory|not a regular file: a directory"):
        read_input_bytes(tmp_path)
