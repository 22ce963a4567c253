add_library(projector INTERFACE)
