# The dependency rule of DESIGN.md, enforced by the include path: each module's public include
# root holds one entry, a link named after the module that points at src/<module>. A target sees
# the roots of the modules it links (transitively, through PUBLIC links) and nothing else, so
# `#include "chem/brine.hpp"` in src/dem fails to compile instead of passing review unnoticed.
function(reactdem_module_includes tgt module)
  set(root ${CMAKE_BINARY_DIR}/module_include/${module})
  file(MAKE_DIRECTORY ${root})
  if(NOT EXISTS ${root}/${module})
    file(CREATE_LINK ${PROJECT_SOURCE_DIR}/src/${module} ${root}/${module} SYMBOLIC)
  endif()
  target_include_directories(${tgt} PUBLIC ${root})
endfunction()
