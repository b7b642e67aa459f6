# Evaluation against ground truth (src/eval): the edge locator that scores texture edges, the
# paper experiment's statistics.
plumbline_test(eval_test
  SOURCES edge_locator_test.cpp paper_stats_test.cpp options_check_test.cpp
  LIBS plumbline_eval)
