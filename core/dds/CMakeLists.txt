# The loopback profile is compiled in as the fallback when CYCLONEDDS_URI is unset.
set(loopback_xml_file ${PROJECT_SOURCE_DIR}/deploy/cyclonedds-loopback.xml)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${loopback_xml_file})
file(READ ${loopback_xml_file} APPRENTICE_LOOPBACK_XML)
string(REGEX REPLACE "<\\?xml[^>]*\\?>" "" APPRENTICE_LOOPBACK_XML "${APPRENTICE_LOOPBACK_XML}")
string(REGEX REPLACE "<!--.*-->" "" APPRENTICE_LOOPBACK_XML "${APPRENTICE_LOOPBACK_XML}")
configure_file(loopback_profile.h.in ${PROJECT_BINARY_DIR}/generated/core/dds/loopback_profile.h @ONLY)

apprentice_library(apprentice_dds
  SOURCES participant.cc qos.cc node.cc validation.cc security.cc heap_retention.cc
  DEPS apprentice_proto apprentice_replay_data apprentice_common)
target_include_directories(apprentice_dds PRIVATE ${PROJECT_BINARY_DIR}/generated)

# Cyclone's DDS Security plugins: Debian ships them outside the default library path.
find_path(APPRENTICE_DDS_SECURITY_PLUGIN_DIR libdds_security_auth.so
  PATHS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/libddsc0debian /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}
        /usr/local/lib /usr/lib
  NO_DEFAULT_PATH)
if(APPRENTICE_DDS_SECURITY_PLUGIN_DIR)
  target_compile_definitions(apprentice_dds PRIVATE
    APPRENTICE_DDS_SECURITY_PLUGIN_DIR="${APPRENTICE_DDS_SECURITY_PLUGIN_DIR}")
else()
  message(WARNING "Cyclone's DDS Security plugins (libdds_security_auth.so) not found: --secure will fail")
endif()
