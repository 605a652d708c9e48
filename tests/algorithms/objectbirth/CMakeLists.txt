tb_add_test(test_objectbirth
  SOURCES test_bayes_confidence.cc test_accumulator.cc test_hand_eye.cc test_model_alignment.cc
  DEPS tb_objectbirth
  LABELS objectbirth)
