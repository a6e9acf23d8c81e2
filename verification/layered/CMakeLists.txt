# study_layered (label study): the paper stream on a coating, the layered model against the FEM and
# the half-space at the film's base interface (Python: drives depostress run and depostress-fem compare).
depostress_python_study(study_layered ${CMAKE_CURRENT_SOURCE_DIR}/study_layered.py
                        $<TARGET_FILE:depostress-fem> LABEL study TIMEOUT 3600)
