# systemd: units and udev rules, installed and packed. Every unit (*.service, *.socket, *.timer,
# *.path) in this folder goes to systemd's unit directory and every *.rules file to udev's, so a
# new file here needs no new line. Relative to the prefix: /usr/lib/... in the Debian package.
set(TANDEM_SYSTEMD_UNITDIR "lib/systemd/system" CACHE STRING "Where systemd units are installed")
set(TANDEM_UDEV_RULESDIR "lib/udev/rules.d" CACHE STRING "Where udev rules are installed")
file(GLOB tandem_units CONFIGURE_DEPENDS *.service *.socket *.timer *.path)
file(GLOB tandem_udev_rules CONFIGURE_DEPENDS *.rules)
install(FILES ${tandem_units} DESTINATION ${TANDEM_SYSTEMD_UNITDIR})
install(FILES ${tandem_udev_rules} DESTINATION ${TANDEM_UDEV_RULESDIR})

# The service's user and its state folders, under the names systemd looks for.
set(TANDEM_SYSUSERSDIR "lib/sysusers.d" CACHE STRING "Where sysusers.d files are installed")
set(TANDEM_TMPFILESDIR "lib/tmpfiles.d" CACHE STRING "Where tmpfiles.d files are installed")
install(FILES tandem.sysusers DESTINATION ${TANDEM_SYSUSERSDIR} RENAME tandem.conf)
install(FILES tandem.tmpfiles DESTINATION ${TANDEM_TMPFILESDIR} RENAME tandem.conf)
