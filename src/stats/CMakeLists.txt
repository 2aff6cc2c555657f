mearm_add_library(stats
  SOURCES
    descriptive.cc
    weibull.cc
    bootstrap.cc)
