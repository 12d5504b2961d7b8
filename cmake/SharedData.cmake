# The team's real data (../shared/data beside the checkout: KITTI frames, ...) for the real-data
# tests. A clone made elsewhere (CI's clean clone, /tmp/fresh) finds it beside the repository it was
# cloned from. Set ROBOT_SHARED_DATA_DIR to point elsewhere; a test whose data is missing says so.
set(_shared_candidates "${PROJECT_SOURCE_DIR}/../shared/data")
execute_process(COMMAND git -C "${PROJECT_SOURCE_DIR}" config --get remote.origin.url
  OUTPUT_VARIABLE _origin OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE _origin_rc)
if(_origin_rc EQUAL 0 AND IS_DIRECTORY "${_origin}")
  list(APPEND _shared_candidates "${_origin}/../shared/data")
endif()
set(_shared_found "${PROJECT_SOURCE_DIR}/../shared/data")
foreach(dir IN LISTS _shared_candidates)
  if(IS_DIRECTORY "${dir}")
    get_filename_component(_shared_found "${dir}" REALPATH)
    break()
  endif()
endforeach()
set(ROBOT_SHARED_DATA_DIR "${_shared_found}" CACHE PATH "The team's shared real data (KITTI sample, ...)")
