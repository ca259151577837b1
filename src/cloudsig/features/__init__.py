"""The features stage (Chapter 4): bounding box and size class, shape distributions and their
fits, the Poly(5,5) surface, symmetry, the per-object feature document and the two matrices."""
