# examples/read_campaign.py (the Python reading example of docs/campaign-file.md) run on the
# bundled campaign with a Python that has h5py (Debian python3-h5py, scripts/install-deps.sh).
set(redmill_h5py_python "")
foreach(candidate /usr/bin/python3 python3)
  find_program(redmill_python_candidate NAMES ${candidate} NO_CACHE)
  if(redmill_python_candidate AND NOT redmill_h5py_python)
    execute_process(COMMAND ${redmill_python_candidate} -c "import h5py, numpy"
                    RESULT_VARIABLE redmill_h5py_missing OUTPUT_QUIET ERROR_QUIET)
    if(redmill_h5py_missing EQUAL 0)
      set(redmill_h5py_python ${redmill_python_candidate})
    endif()
  endif()
  unset(redmill_python_candidate)
endforeach()
if(NOT redmill_h5py_python)
  message(STATUS "examples: no python3 with h5py (scripts/install-deps.sh): "
                 "read_campaign.py is not tested")
  return()
endif()
# The bundled campaign: 135 postures, 2592 records (864 hits x 3 channels); good hits peak at 150 N +-20 % (the planted
# overloads clip at the rail, 307 N), so the median peak force is near 150 N only when counts,
# steps and sensitivities are all applied (counts alone: ~20 000; volts: ~0.012).
add_test(NAME examples.read_campaign_py
         COMMAND ${redmill_h5py_python} ${PROJECT_SOURCE_DIR}/examples/read_campaign.py
                 ${PROJECT_SOURCE_DIR}/datasets/paper_cell/campaign.h5)
set_tests_properties(examples.read_campaign_py PROPERTIES LABELS unit
  PASS_REGULAR_EXPRESSION "postures 135 records 2592 median_peak_force_n 1[3-6][0-9]\\.[0-9]")
