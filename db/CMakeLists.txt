# Storage (SQLite) lands with the "Storage, REST API and SVG plots" issue; nothing is built
# here yet.
