# The Ruckig an installed lindelta brings (the PyPI wheel's library without
# its cloud client): ruckig::ruckig, unless the consumer already has one.
if(NOT TARGET ruckig::ruckig)
  add_library(ruckig::ruckig STATIC IMPORTED)
  get_filename_component(_root "${CMAKE_CURRENT_LIST_DIR}/../../.." ABSOLUTE)
  set_target_properties(ruckig::ruckig PROPERTIES IMPORTED_LOCATION "${_root}/lib/libruckig.a"
    INTERFACE_INCLUDE_DIRECTORIES "${_root}/include" INTERFACE_COMPILE_FEATURES cxx_std_20)
endif()
set(ruckig_FOUND TRUE)
