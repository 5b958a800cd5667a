# Install rules beside the binary's (cli/CMakeLists.txt) and the Debian package
# (docs/operations.md, "Install as a service"): `cpack -G DEB` in the build folder.
# The unit and the default config go to their absolute Debian places; the rest under the
# prefix (/usr in the package).
install(FILES ${CMAKE_CURRENT_SOURCE_DIR}/rewardaudit.service DESTINATION /lib/systemd/system)
install(FILES ${CMAKE_CURRENT_SOURCE_DIR}/serve.yaml DESTINATION /etc/rewardaudit)
install(FILES ${PROJECT_SOURCE_DIR}/LICENSE DESTINATION share/doc/rewardaudit RENAME copyright)
install(FILES ${PROJECT_SOURCE_DIR}/README.md ${PROJECT_SOURCE_DIR}/docs/operations.md
              ${PROJECT_SOURCE_DIR}/docs/service.md ${PROJECT_SOURCE_DIR}/docs/scale-out.md
              ${PROJECT_SOURCE_DIR}/api_spec/openapi.yaml
        DESTINATION share/doc/rewardaudit)
# The Slurm array-job script and its manual (docs/operations.md, "Slurm workers"): sbatch
# reads the script, so it needs no execute bit.
install(FILES ${CMAKE_CURRENT_SOURCE_DIR}/slurm/rewardaudit-workers.sbatch ${CMAKE_CURRENT_SOURCE_DIR}/slurm/README.md
        DESTINATION share/doc/rewardaudit/examples/slurm)

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME rewardaudit)
set(CPACK_PACKAGE_VENDOR "rewardaudit")
set(CPACK_PACKAGE_CONTACT "rewardaudit maintainers <rewardaudit@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "Audit and rank RL reward functions without training (HTTP/JSON service)")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_STRIP_FILES ON)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_LICENSE Apache-2.0)
# Library dependencies from the binary (dpkg-shlibdeps); adduser for postinst; pg_dump,
# pg_restore and psql for backups of a PostgreSQL store only.
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "adduser")
set(CPACK_DEBIAN_PACKAGE_SUGGESTS "postgresql-client, sqlite3")
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA
  ${CMAKE_CURRENT_SOURCE_DIR}/debian/postinst ${CMAKE_CURRENT_SOURCE_DIR}/debian/prerm
  ${CMAKE_CURRENT_SOURCE_DIR}/debian/postrm ${CMAKE_CURRENT_SOURCE_DIR}/debian/conffiles)
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)
include(CPack)
