# cmake -DSOURCE_DIR=<repo> -P cmake/CheckLayering.cmake
# The README's layout table as a check: every #include "folder/..." in a
# library folder must name that folder or one it may depend on, and only
# tests (x_test.cc) include test_support/. Fails naming the file, the line and
# the include (tests/CMakeLists.txt runs it as the test layering_test).
set(allowed_util "")
set(allowed_solver util)
set(allowed_eval solver util)
set(allowed_io eval solver util)
set(allowed_aris io eval solver util)
set(allowed_writers io eval solver util)
set(allowed_datasets io eval solver util)
set(allowed_label writers io eval solver util)
set(allowed_distill label writers io eval solver util)
set(allowed_apps distill label datasets writers aris io eval solver util)
set(allowed_python apps label writers io eval solver util)
set(allowed_test_support label io eval solver util)
set(folders util solver eval io aris writers datasets label distill apps
    python test_support)

set(violations "")
foreach(folder IN LISTS folders)
  file(GLOB sources ${SOURCE_DIR}/${folder}/*.h ${SOURCE_DIR}/${folder}/*.cc)
  foreach(source IN LISTS sources)
    get_filename_component(name ${source} NAME)
    set(allowed ${folder} ${allowed_${folder}})
    if(name MATCHES "_test\\.cc$")
      list(APPEND allowed test_support)
    endif()
    file(STRINGS ${source} includes REGEX "^#include \"[a-z_]+/")
    foreach(line IN LISTS includes)
      string(REGEX REPLACE "^#include \"([a-z_]+)/.*" "\\1" target "${line}")
      list(FIND allowed ${target} index)
      if(index EQUAL -1)
        string(APPEND violations
               "\n  ${folder}/${name}: ${line} (${folder}/ may use: "
               "${allowed_${folder}})")
      endif()
    endforeach()
  endforeach()
endforeach()
if(violations)
  message(FATAL_ERROR "includes that break the layout table (README.md):"
                      "${violations}")
endif()
message(STATUS "layout table kept: no folder includes one above it")
