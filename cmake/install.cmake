# Installing granfem (`cmake --install build --prefix PREFIX`, `make install`)
# and its Debian package (CPack, `make package`). The layout is fixed, because
# the binaries find their data relative to themselves at run time
# (pipelines/config/installed_configs.hpp), never by a path compiled in:
#   PREFIX/bin/granfem, PREFIX/bin/granfem-bench
#   PREFIX/share/granfem/configs/   the shipped configs, schema.json, README.md
#   PREFIX/share/man/man1/granfem.1 the help of every subcommand, as a man page
#   PREFIX/share/doc/granfem/README.md
# The one font comes from its Debian package (fonts-dejavu-core), at its
# system path, like the shared libraries.

install(TARGETS granfem granfem-bench RUNTIME DESTINATION bin)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/configs/ DESTINATION share/granfem/configs)
install(FILES ${PROJECT_SOURCE_DIR}/README.md DESTINATION share/doc/granfem)

# The man page is the CLI's own --help text (cmake/man_page.cmake), so it
# cannot drift from the options.
set(GRANFEM_MAN_PAGE ${PROJECT_BINARY_DIR}/granfem.1)
add_custom_command(OUTPUT ${GRANFEM_MAN_PAGE}
  COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:granfem> -DOUT=${GRANFEM_MAN_PAGE}
          -DVERSION=${PROJECT_VERSION} -P ${PROJECT_SOURCE_DIR}/cmake/man_page.cmake
  DEPENDS granfem ${PROJECT_SOURCE_DIR}/cmake/man_page.cmake
  COMMENT "granfem.1 from granfem --help")
add_custom_target(granfem_man ALL DEPENDS ${GRANFEM_MAN_PAGE})
install(FILES ${GRANFEM_MAN_PAGE} DESTINATION share/man/man1)

# The Debian package: Depends is what dpkg-shlibdeps derives from the
# binaries' shared libraries (VTK, OSMesa, EGL, libav*, Gmsh, OpenMP...),
# runtime packages only, plus the font, which is read by path.
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME granfem)
set(CPACK_PACKAGE_VENDOR "granfem developers")
set(CPACK_PACKAGE_CONTACT "granfem developers")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
    "explicit finite elements for granular flows of deformable grains, with headless rendering")
set(CPACK_PACKAGE_DESCRIPTION
    "granfem runs JSON-configured shear-cell scenes of deformable grains and writes stress fringe images, force chains, plots, movies and report.json, without a display (OSMesa). granfem nightly re-solves and re-renders only what changed; the paper's configs are in /usr/share/granfem/configs.")
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "fonts-dejavu-core")
# The EGL backend (render.backend "egl") loads Mesa's drivers at run time;
# the default OSMesa backend needs nothing beyond Depends.
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "libgl1-mesa-dri")
set(CPACK_STRIP_FILES ON)
include(CPack)

# Installs into a temporary prefix, moves it, and runs from there with the
# checkout out of reach; builds the package, checks its Depends and installs
# it with apt (root only; skipped otherwise). `ctest -L install`.
foreach(mode prefix package)
  add_test(NAME install_${mode}
    COMMAND bash ${PROJECT_SOURCE_DIR}/tests/install/test_install.sh ${mode}
            ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR} ${PROJECT_VERSION})
  set_tests_properties(install_${mode} PROPERTIES LABELS install TIMEOUT 600 SKIP_RETURN_CODE 77)
endforeach()
