# The Python package `cdas` (docs/python.md): the compiled core _core (pybind11) and the Python
# files beside it, laid out in build/python/cdas so that PYTHONPATH=build/python imports it.
# Debian's interpreter, /usr/bin/python3, is the one whose numpy, pytest and torch the package and
# its tests use; set Python_EXECUTABLE for another.
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.6 CONFIG REQUIRED)

set(CDAS_PYTHON_EXECUTABLE ${Python_EXECUTABLE} PARENT_SCOPE)
set(package_dir ${CMAKE_BINARY_DIR}/python/cdas)
# NO_EXTRAS: no link-time optimisation over the static libraries (minutes), no strip.
pybind11_add_module(cdas_python MODULE NO_EXTRAS src/module.cpp)
set_target_properties(cdas_python PROPERTIES OUTPUT_NAME _core LIBRARY_OUTPUT_DIRECTORY ${package_dir})
target_link_libraries(cdas_python PRIVATE cdas_config cdas_planner)

file(GLOB package_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cdas/*.py)
foreach(f ${package_files})
  get_filename_component(name ${f} NAME)
  configure_file(${f} ${package_dir}/${name} COPYONLY)
endforeach()

# make install: into PREFIX/lib/python3/dist-packages, which Debian's python3 searches under /usr/local.
set(CDAS_PYTHON_INSTALL_DIR lib/python3/dist-packages CACHE STRING "Where make install puts the cdas package, under the prefix")
install(TARGETS cdas_python LIBRARY DESTINATION ${CDAS_PYTHON_INSTALL_DIR}/cdas)
install(FILES ${package_files} DESTINATION ${CDAS_PYTHON_INSTALL_DIR}/cdas)
