"""The triangle-mesh type shared by the generator, the loaders and the samplers."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray


@dataclass(frozen=True)
class Mesh:
    """A triangle mesh: ``vertices`` (n, 3) float64 in metres, ``faces`` (m, 3) int64 indices."""

    vertices: NDArray[np.float64]
    faces: NDArray[np.int64]

    def __post_init__(self) -> None:
        object.__setattr__(self, "vertices", np.asarray(self.vertices, dtype=np.float64).reshape(-1, 3))
        object.__setattr__(self, "faces", np.asarray(self.faces, dtype=np.int64).reshape(-1, 3))

    def triangle_areas(self) -> NDArray[np.float64]:
        """Area of every face (m,), from half the norm of the edge cross product."""
        a, b, c = (self.vertices[self.faces[:, k]] for k in range(3))
        return 0.5 * np.linalg.norm(np.cross(b - a, c - a), axis=1)

    def area(self) -> float:
        """Total surface area."""
        return float(self.triangle_areas().sum()) if len(self.faces) else 0.0

    def transformed(
        self,
        rotation: NDArray[np.float64] | None = None,
        translation: NDArray[np.float64] | None = None,
        scale: float | NDArray[np.float64] = 1.0,
    ) -> "Mesh":
        """Return ``rotation @ (scale * v) + translation`` for every vertex (faces unchanged)."""
        v = self.vertices * np.asarray(scale, dtype=np.float64)
        if rotation is not None:
            v = v @ np.asarray(rotation, dtype=np.float64).T
        if translation is not None:
            v = v + np.asarray(translation, dtype=np.float64)
        return Mesh(v, self.faces)

    @staticmethod
    def merge(*meshes: "Mesh") -> "Mesh":
        """Concatenate meshes into one, re-indexing faces."""
        offsets = np.cumsum([0] + [len(m.vertices) for m in meshes[:-1]])
        vertices = np.concatenate([m.vertices for m in meshes]) if meshes else np.zeros((0, 3))
        faces = (
            np.concatenate([m.faces + off for m, off in zip(meshes, offsets)])
            if meshes
            else np.zeros((0, 3), dtype=np.int64)
        )
        return Mesh(vertices, faces)
