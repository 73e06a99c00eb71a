# `import headkit`: pybind11 bindings of the host library, built with the project. The
# package directory (headkit/__init__.py and the _headkit module) is assembled in the
# build tree, so PYTHONPATH=build/release/host/python works without installing.
find_package(pybind11 2.6 CONFIG REQUIRED)
# NO_EXTRAS: no link-time optimisation or stripping (a few hundred KiB more, a quicker
# build, and no lto-wrapper chatter in CI logs); symbols stay hidden either way.
pybind11_add_module(headkit_python MODULE NO_EXTRAS src/module.cpp src/bind_kinematics.cpp src/bind_vision.cpp
                    src/bind_device.cpp)
set_target_properties(headkit_python PROPERTIES OUTPUT_NAME _headkit
                      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/headkit)
target_link_libraries(headkit_python PRIVATE headkit::host)
# Only PyInit__headkit leaves the module: the static libraries inside it stay private, so
# they cannot clash with another extension's copy of the same names (OpenCV's, say).
target_link_options(headkit_python PRIVATE -Wl,--exclude-libs,ALL)
headkit_strict(headkit_python)
configure_file(headkit/__init__.py ${CMAKE_CURRENT_BINARY_DIR}/headkit/__init__.py COPYONLY)

set(HEADKIT_PYTHON_DIR ${CMAKE_CURRENT_BINARY_DIR} PARENT_SCOPE)
set(HEADKIT_PYTHON_INSTALL_DIR
    "${CMAKE_INSTALL_LIBDIR}/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages/headkit")
install(TARGETS headkit_python LIBRARY DESTINATION ${HEADKIT_PYTHON_INSTALL_DIR})
install(FILES headkit/__init__.py DESTINATION ${HEADKIT_PYTHON_INSTALL_DIR})
