"""The data stage (Chapter 3): the embedded generator, mesh and point-cloud readers and writers,
sampling, simulated scans and the dataset manifest."""
