# The dissertation's own Gaussian and sinusoid fits (Section 4.3.5, Appendix A): an overlay on
# top of any dataset's configuration. gauss8 and sin8 become MATLAB Curve Fitting Toolbox's free
# fits as the text ran them (every centre, width and frequency free, MATLAB's default bounds and
# start points, its TolFun/TolX 1e-6, MaxIter 400, MaxFunEvals 600) instead of the default
# well-posed fits (centres fixed on the slice grid, frequencies on the cycle grid). fourier8, the
# Poly(5,5) surface and everything else are unchanged; the vectors keep their 203/263 attributes.
# docs/deviations.md, "The text's own fits as an overlay", says why the default differs;
# docs/benchmarks.md has both ways side by side.
#
# Run it in a second checkout, so that the default run's results stay as they are (README):
#   git clone . ../cloudsig-dissertation-fits && cd ../cloudsig-dissertation-fits
#   PYTHONPATH=$PWD/src snakemake -j2 --configfile configs/dissertation-fits.yaml
# and on ModelNet10:
#   PYTHONPATH=$PWD/src snakemake -j2 --configfile configs/modelnet10.yaml configs/dissertation-fits.yaml
fits:
  style: matlab
