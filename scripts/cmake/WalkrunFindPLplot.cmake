# PLplot (Debian libplplot-dev; the cairo drivers pdfcairo/svgcairo/pngcairo come with plplot-driver-cairo):
# the imported target PkgConfig::PLPLOT_CXX (C++ binding plstream) for walkrun::reports.
find_package(PkgConfig REQUIRED)
if(NOT TARGET PkgConfig::PLPLOT_CXX)
  pkg_check_modules(PLPLOT_CXX REQUIRED IMPORTED_TARGET plplot-c++ plplot)
endif()
