tb_add_test(test_relations
  SOURCES test_primitive_relations.cc
  DEPS tb_relations
  LABELS relations)
