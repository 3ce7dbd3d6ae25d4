# The plug-in host: loads a plug-in (dlopen, named by its file's SHA-256) and runs it, every
# period checked, in process or in a child (--isolate). nurbs-verify, nurbs-stress and
# nurbs-bench link it; it links no part of the verifier.
add_library(nurbs_plugin_host STATIC src/host.cpp src/call_watch.cpp src/stdout_capture.cpp src/elf_check.cpp
  src/isolated_child.cpp)
add_library(nurbs::plugin_host ALIAS nurbs_plugin_host)
target_include_directories(nurbs_plugin_host PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(nurbs_plugin_host
  PUBLIC nurbs::core nurbs::io nurbs::plugin_abi nurbs::gates Threads::Threads
  PRIVATE OpenSSL::Crypto ${CMAKE_DL_LIBS})
