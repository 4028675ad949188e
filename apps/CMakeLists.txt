add_executable(huauv huauv/main.cpp)
target_link_libraries(huauv PRIVATE huauv_experiment CLI11::CLI11)
# `cmake --install build` puts huauv on the PATH: PREFIX/bin/huauv (default prefix /usr/local;
# scripts/quickstart.sh installs to /usr/local as root, else to ~/.local).
include(GNUInstallDirs)
install(TARGETS huauv RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

target_link_libraries(huauv PRIVATE huauv_view)  # huauv view (lib/view)
