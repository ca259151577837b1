"""Tests of the procedural default dataset (Section 3.5, Table 3.1; size classes of Table 4.2)."""

from __future__ import annotations

import hashlib
import time
from collections import Counter

import numpy as np
import pytest

from cloudsig.data import generator as G
from cloudsig.data import primitives as P
from cloudsig.data.mesh import Mesh
from cloudsig.figures.contact_sheet import contact_sheet

# Table 4.2 thresholds (cm^3): very small < 200 <= small < 1000 <= medium < 1e5 <= large < 1e7.
THRESHOLDS_CM3 = (200.0, 1_000.0, 100_000.0, 10_000_000.0)
SIZE_NAMES = ("very_small", "small", "medium", "large", "very_large")


def bbox_volume_cm3(mesh: Mesh) -> float:
    extent = mesh.vertices.max(axis=0) - mesh.vertices.min(axis=0)
    return float(np.prod(extent) * 1e6)


def size_class(volume_cm3: float) -> str:
    return SIZE_NAMES[int(np.searchsorted(THRESHOLDS_CM3, volume_cm3, side="right"))]


@pytest.fixture(scope="module")
def full_dataset() -> tuple[list[G.ObjectSpec], list[Mesh], float]:
    plan = G.dataset_plan(global_seed=7, scan_fraction=0.25)
    t0 = time.perf_counter()
    meshes = [G.generate_object(s.class_name, s.seed) for s in plan]
    return plan, meshes, time.perf_counter() - t0


# ------------------------------------------------------------------------------------------
# Table 3.1 and the plan
# ------------------------------------------------------------------------------------------
def test_class_counts_match_table_3_1() -> None:
    assert len(G.CLASS_COUNTS) == 50
    assert sum(G.CLASS_COUNTS.values()) == 300
    names = list(G.CLASS_COUNTS)
    assert names[0] == "armchair" and names[-1] == "wine_glass"
    assert names.index("coffee_cup") + 1 == names.index("clip")  # Table 3.1 rows 17, 18
    expected = {"car": 24, "wine_glass": 20, "cellphone": 16, "gun": 16, "candle_holder": 12,
                "knife": 12, "beverage_can": 8, "book": 8, "chair": 8, "ottoman": 8,
                "soccer_ball": 8, "spray_can": 8}  # fmt: skip
    for name, count in expected.items():
        assert G.CLASS_COUNTS[name] == count
    assert all(v == 4 for k, v in G.CLASS_COUNTS.items() if k not in expected)


def test_object_seed_is_blake2b_and_stable() -> None:
    digest = hashlib.blake2b(b"3:wine_glass_003", digest_size=8).digest()
    assert G.object_seed(3, "wine_glass_003") == int.from_bytes(digest, "little") >> 1
    assert G.object_seed(3, "wine_glass_003") != G.object_seed(4, "wine_glass_003")
    assert G.object_seed(3, "wine_glass_003") != G.object_seed(3, "wine_glass_004")


def test_dataset_plan_ids_seeds_and_scan_share() -> None:
    plan = G.dataset_plan(11, 0.2)
    assert len(plan) == 300
    assert plan[0].object_id == "armchair_001" and plan[0].instance == 1
    assert plan[-1].object_id == "wine_glass_020"
    assert Counter(s.class_name for s in plan) == Counter(G.CLASS_COUNTS)
    assert len({s.seed for s in plan}) == 300
    assert all(s.seed == G.object_seed(11, s.object_id) for s in plan)
    sources = Counter(s.source for s in plan)
    assert sources == {"scan": 60, "cad": 240}
    assert G.dataset_plan(11, 0.2) == plan  # deterministic
    other = G.dataset_plan(12, 0.2)
    assert {s.object_id for s in other if s.source == "scan"} != {
        s.object_id for s in plan if s.source == "scan"
    }
    assert all(s.source == "cad" for s in G.dataset_plan(11, 0.0))
    assert all(s.source == "scan" for s in G.dataset_plan(11, 1.0))


def test_dataset_plan_subset_and_cap() -> None:
    plan = G.dataset_plan(0, 0.5, classes=["wine_glass", "clip"], instances_per_class=3)
    assert [s.object_id for s in plan] == [
        "clip_001", "clip_002", "clip_003", "wine_glass_001", "wine_glass_002", "wine_glass_003",
    ]  # fmt: skip
    assert sum(s.source == "scan" for s in plan) == 3
    with pytest.raises(ValueError, match="valid classes"):
        G.dataset_plan(0, 0.5, classes=["spaceship"])
    with pytest.raises(ValueError):
        G.dataset_plan(0, 1.5)


def test_unknown_class_lists_valid_classes() -> None:
    with pytest.raises(ValueError, match="armchair.*wine_glass"):
        G.generate_object("teapot", 1)


# ------------------------------------------------------------------------------------------
# Determinism and transforms
# ------------------------------------------------------------------------------------------
def test_generate_object_is_deterministic() -> None:
    a = G.generate_object("wine_glass", 12345)
    b = G.generate_object("wine_glass", 12345)
    c = G.generate_object("wine_glass", 12346)
    assert a.vertices.tobytes() == b.vertices.tobytes()
    assert a.faces.tobytes() == b.faces.tobytes()
    assert a.vertices.shape != c.vertices.shape or not np.array_equal(a.vertices, c.vertices)


def test_object_is_similarity_transform_of_canonical() -> None:
    """generate_object = rotation * jitter * canonical + translation, jitter within +-15 %."""
    for name, seed in [("chair", 1), ("truck", 2), ("clip", 3), ("mug", 4)]:
        canon = G.generate_canonical(name, np.random.default_rng(seed))
        obj = G.generate_object(name, seed)
        assert np.array_equal(canon.faces, obj.faces)
        scale = np.sqrt(obj.area() / canon.area())
        assert 1 - G.SIZE_JITTER - 1e-9 <= scale <= 1 + G.SIZE_JITTER + 1e-9
        # Solve obj = canon @ M + t by least squares; M / scale must be a proper rotation.
        X = np.column_stack([canon.vertices, np.ones(len(canon.vertices))])
        sol, *_ = np.linalg.lstsq(X, obj.vertices, rcond=None)
        rot = sol[:3].T / scale
        assert np.allclose(rot @ rot.T, np.eye(3), atol=1e-8)
        assert np.isclose(np.linalg.det(rot), 1.0)
        assert np.allclose(X @ sol, obj.vertices, atol=1e-9)


def test_random_rotation_proper_and_uniform() -> None:
    rng = np.random.default_rng(0)
    rots = np.array([P.random_rotation(rng) for _ in range(4000)])
    assert np.allclose(np.einsum("nij,nkj->nik", rots, rots), np.eye(3), atol=1e-12)
    assert np.allclose(np.linalg.det(rots), 1.0)
    # Haar measure: E[R] = 0 and the image of a fixed axis is uniform on the sphere.
    assert np.abs(rots.mean(axis=0)).max() < 0.05
    z = rots[:, :, 2]
    assert np.allclose((z**2).mean(axis=0), 1 / 3, atol=0.02)
    counts, _ = np.histogram(z[:, 2], bins=4, range=(-1, 1))  # uniform in cos(theta)
    assert counts.min() > 0.85 * 1000 and counts.max() < 1.15 * 1000


# ------------------------------------------------------------------------------------------
# Geometry of every class and of the full dataset
# ------------------------------------------------------------------------------------------
@pytest.mark.parametrize("name", list(G.CLASS_COUNTS))
def test_every_class_is_an_assembly(name: str) -> None:
    parts = G.generate_parts(name, np.random.default_rng(5))
    assert len(parts) >= 2
    for part in parts:
        assert len(part.faces) > 0 and part.area() > 0
        assert np.isfinite(part.vertices).all()


def test_full_dataset_meshes_are_valid(full_dataset) -> None:
    _, meshes, seconds = full_dataset
    assert seconds < 15.0
    for mesh in meshes:
        assert np.isfinite(mesh.vertices).all()
        assert mesh.faces.min() >= 0 and mesh.faces.max() < len(mesh.vertices)
        f = mesh.faces
        assert not ((f[:, 0] == f[:, 1]) | (f[:, 1] == f[:, 2]) | (f[:, 0] == f[:, 2])).any()
        assert mesh.triangle_areas().min() > 0
        assert 24 <= len(mesh.faces) <= 20_000  # box-only assemblies are low-poly but exact


def test_all_size_classes_populated(full_dataset) -> None:
    plan, meshes, _ = full_dataset
    classes = Counter(size_class(bbox_volume_cm3(m)) for m in meshes)
    assert set(classes) == set(SIZE_NAMES)
    assert classes["medium"] + classes["large"] > 150  # most objects are medium / large
    by_name = {s.class_name: size_class(bbox_volume_cm3(m)) for s, m in zip(plan, meshes)}
    assert by_name["clip"] == "very_small" and by_name["ring"] == "very_small"
    assert by_name["truck"] == "very_large" and by_name["mixer_truck"] == "very_large"


def test_real_world_sizes() -> None:
    def max_side(name: str, seed: int) -> float:
        m = G.generate_canonical(name, np.random.default_rng(seed))
        return float((m.vertices.max(axis=0) - m.vertices.min(axis=0)).max())

    for seed in range(8):
        assert 0.025 < max_side("clip", seed) < 0.1
        assert 0.012 < max_side("ring", seed) < 0.04
        assert 4.0 < max_side("truck", seed) < 11.0
        assert 3.3 < max_side("car", seed) < 5.5
        assert 0.1 < max_side("wine_glass", seed) < 0.3
        assert 0.6 < max_side("chair", seed) < 1.3


def test_canonical_is_upright_and_centred() -> None:
    m = G.generate_canonical("traffic_light", np.random.default_rng(0))
    lo, hi = m.vertices.min(axis=0), m.vertices.max(axis=0)
    assert np.allclose(lo + hi, 0.0, atol=1e-12)
    extent = hi - lo
    assert extent[2] == extent.max()  # the pole stands along z


def test_confusable_families_overlap() -> None:
    """Shared families have overlapping sizes, so size alone cannot separate them."""

    def longest(name: str) -> np.ndarray:
        meshes = [G.generate_canonical(name, np.random.default_rng(s)) for s in range(30)]
        return np.array([np.ptp(m.vertices, axis=0).max() for m in meshes])

    for a, b in [("car", "sport_car"), ("mug", "coffee_cup"), ("shoe", "wedge_shoe"),
                 ("spray_can", "beverage_can"), ("chair", "office_chair")]:  # fmt: skip
        ea, eb = longest(a), longest(b)
        assert max(ea.min(), eb.min()) < min(ea.max(), eb.max()), (a, b)


# ------------------------------------------------------------------------------------------
# Primitives
# ------------------------------------------------------------------------------------------
def test_primitive_volumes_and_orientation() -> None:
    n = 64
    polygon = n / 2 * np.sin(2 * np.pi / n)  # area of the inscribed n-gon of a unit circle
    assert np.isclose(P.signed_volume(P.box((1, 2, 3))), 6.0)
    assert np.isclose(P.signed_volume(P.cylinder(1.0, 2.0, n)), 2 * polygon)
    assert np.isclose(P.signed_volume(P.cone(1.0, 3.0, n)), polygon)
    assert np.isclose(P.signed_volume(P.sphere(1.0, 96, 48)), 4 / 3 * np.pi, rtol=5e-3)
    assert np.isclose(
        P.signed_volume(P.torus(2.0, 0.5, 96, 48)), 2 * np.pi**2 * 2 * 0.25, rtol=5e-3
    )
    assert np.isclose(
        P.signed_volume(P.capsule(1.0, 2.0, 96, 24)), 2 * np.pi + 4 / 3 * np.pi, rtol=5e-3
    )
    assert np.isclose(P.signed_volume(P.icosphere(4)), 4 / 3 * np.pi, rtol=5e-3)
    tube = P.tube(np.linspace([0, 0, 0], [3, 1, 0], 5), 1.0, n)
    assert np.isclose(P.signed_volume(tube), polygon * np.sqrt(10))
    between = P.cylinder_between((1, 2, 3), (2, 4, 5), 0.5, n)
    assert np.isclose(P.signed_volume(between), polygon * 0.25 * 3.0)


def test_extrude_and_ear_clipping_of_nonconvex_outline() -> None:
    # L-shape (area 3) given clockwise, with a collinear notch vertex
    outline = np.array([[0, 0], [0, 2], [1, 2], [1, 1], [2, 1], [2, 0], [1, 0]], dtype=float)
    tris = P.triangulate_polygon(outline[::-1])
    assert tris.shape == (5, 3)
    m = P.extrude(outline, 0.0, 0.5)
    assert np.isclose(P.signed_volume(m), 1.5)
    assert m.triangle_areas().min() > 0
    star_t = np.linspace(0, 2 * np.pi, 60, endpoint=False)
    r = 1 + 0.4 * np.sin(5 * star_t)
    star = np.stack([r * np.cos(star_t), r * np.sin(star_t)], -1)
    area = 0.5 * np.sum(star[:, 0] * np.roll(star[:, 1], -1) - np.roll(star[:, 0], -1) * star[:, 1])
    assert np.isclose(P.signed_volume(P.extrude(star, 0.0, 1.0)), area)


def test_rotation_helpers() -> None:
    r = P.rotation_matrix((0, 0, 1), np.pi / 2)
    assert np.allclose(r @ [1, 0, 0], [0, 1, 0])
    for d in ([1, 2, 3], [0, 0, -1], [0, 0, 1], [1e-3, 0, -1]):
        q = P.rotation_from_z(d)
        assert np.allclose(q @ [0, 0, 1], np.asarray(d) / np.linalg.norm(d))
        assert np.isclose(np.linalg.det(q), 1.0)


# ------------------------------------------------------------------------------------------
# Contact sheet
# ------------------------------------------------------------------------------------------
def test_contact_sheet_draws_point_cloud_datasets(tmp_path) -> None:
    """A folder dataset of scans (ModelNet's .pcd) has clouds, not meshes: drawn as they are."""
    from cloudsig.data.io import PointCloud
    from cloudsig.figures.contact_sheet import _panel_points

    rng = np.random.default_rng(0)
    cloud = PointCloud(rng.normal(size=(2000, 3)))
    shown, bounds = _panel_points(cloud, 500, np.random.default_rng(1))
    assert shown.shape == (500, 3) and np.array_equal(bounds, cloud.points)
    assert len({tuple(p) for p in shown}) == 500  # thinned without repeating a point
    small, _ = _panel_points(PointCloud(cloud.points[:100]), 500, np.random.default_rng(1))
    assert np.array_equal(small, cloud.points[:100])
    mixed = {"scan": cloud, "clip": G.generate_canonical("clip", np.random.default_rng(0))}
    contact_sheet(mixed, tmp_path / "sheet.png", None, points_per_object=300, seed=1)
    assert (tmp_path / "sheet.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_contact_sheet_writes_png_and_pdf(tmp_path) -> None:
    meshes = {c: G.generate_canonical(c, np.random.default_rng(0)) for c in ("clip", "mug", "car")}
    png, pdf = tmp_path / "sheet.png", tmp_path / "sheet.pdf"
    contact_sheet(meshes, png, pdf, points_per_object=300, seed=1)
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert pdf.read_bytes()[:5] == b"%PDF-"
    assert not list(tmp_path.glob(".*.tmp"))
