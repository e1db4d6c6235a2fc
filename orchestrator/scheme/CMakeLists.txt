# The coupling schemes (one per run.mode) and the services as they use them; part of
# mushy_orchestrator (they talk to the services through ServiceHandle).
target_sources(
  mushy_orchestrator
  PRIVATE stroke_services.cc
          coupling_scheme.cc
          fem_scheme.cc
          one_way_scheme.cc
          fem_only_scheme.cc
          two_way_scheme.cc
          explicit_scheme.cc
          implicit_scheme.cc
          replay_scheme.cc
          rigid_dies_scheme.cc)
