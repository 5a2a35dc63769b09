# fusion: the method of ../shared/design/method.md on one building. Knows no files.
semanticmesh_module(fusion
  src/quality.cpp
  src/parameterize.cpp
)
target_link_libraries(semanticmesh_fusion PUBLIC semanticmesh::core)
