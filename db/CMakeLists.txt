find_package(SQLite3 REQUIRED)

# Schema migrations: db/migrations/NNN_name.sql, applied in order at open. They are compiled into
# the library (one C++ raw string each), so `hem serve` needs no files beside the binary.
file(GLOB HEM_DB_MIGRATIONS CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/migrations/*.sql")
list(SORT HEM_DB_MIGRATIONS)
set(HEM_DB_EMBEDDED "${CMAKE_CURRENT_BINARY_DIR}/generated/embedded_migrations.cpp")
add_custom_command(
  OUTPUT "${HEM_DB_EMBEDDED}"
  COMMAND "${CMAKE_COMMAND}" -D "OUTPUT=${HEM_DB_EMBEDDED}" -D "MIGRATIONS_DIR=${CMAKE_CURRENT_SOURCE_DIR}/migrations"
          -P "${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_migrations.cmake"
  DEPENDS ${HEM_DB_MIGRATIONS} "${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_migrations.cmake"
  COMMENT "Embedding ${CMAKE_CURRENT_SOURCE_DIR}/migrations/*.sql"
  VERBATIM)

# One concept per file: every src/*.cpp is part of the library.
file(GLOB HEM_DB_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp")
add_library(hem_db ${HEM_DB_SOURCES} "${HEM_DB_EMBEDDED}")
add_library(hem::db ALIAS hem_db)
target_include_directories(hem_db PUBLIC include PRIVATE src)
target_link_libraries(hem_db PUBLIC hem::core SQLite::SQLite3 PRIVATE hem_warnings)
