seal_add_test(NAME common_config_test SOURCES config_test.cpp LIBS seal::common LABELS unit)
seal_embed_text(common_config_test sample.schema.json sample_schema)
seal_add_test(NAME common_process_test SOURCES process_test.cpp LIBS seal::common LABELS unit)
seal_add_test(NAME common_shipped_files_test SOURCES shipped_files_test.cpp LIBS seal::common LABELS unit)
seal_add_test(NAME common_schema_doc_test SOURCES schema_doc_test.cpp LIBS seal::common LABELS unit)
# docs/scenarios.md's field tables are the schemas' (regenerate: seal-schema-doc docs/scenarios.md).
add_test(NAME docs_schema_tables_test
  COMMAND seal-schema-doc ${PROJECT_SOURCE_DIR}/docs/scenarios.md --schemas ${PROJECT_SOURCE_DIR}/schemas --check)
set_tests_properties(docs_schema_tables_test PROPERTIES LABELS unit)
seal_label_targets(unit seal-schema-doc)
