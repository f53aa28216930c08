# The pages in a real browser: makes report.html and index.html of the clean
# sample session, reproduce.html, a sweep.html and a stability.html, then
# opens each in headless Chromium (check_pages.js). Screenshots go to SHOTS
# for a person to look at.
#
#   cmake -DOCTOARM=build/octoarm -DNODE=node -DCHROMIUM=chromium -DWEB=compare/web
#         -DWORK=dir -DSHOTS=dir -P browser_test.cmake   (from the repository root)
file(REMOVE_RECURSE ${WORK})
foreach(command "run;data/sessions/clean" "reproduce"
    "equilibrium;data/scenarios/bend_formation.json;--sweep;control.mu_tilde=5,10,20,40"
    "stability;data/scenarios/bend_formation.json;--sweep;control.mu_tilde=10:60:10")
  list(GET command 0 name)
  execute_process(COMMAND ${OCTOARM} ${command} --quiet --out ${WORK}/${name}
    RESULT_VARIABLE status OUTPUT_VARIABLE output ERROR_VARIABLE output)
  if(NOT status EQUAL 0)
    message(FATAL_ERROR "octoarm ${command} failed (${status}): ${output}")
  endif()
endforeach()
execute_process(
  COMMAND ${CMAKE_COMMAND} -E env OCTOARM_WEB=${WEB}
          ${NODE} ${CMAKE_CURRENT_LIST_DIR}/check_pages.js ${CHROMIUM} ${SHOTS}
          ${WORK}/run/clean/report.html ${WORK}/run/index.html ${WORK}/reproduce/reproduce.html
          ${WORK}/equilibrium/sweep.html ${WORK}/stability/stability.html
  RESULT_VARIABLE status)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "a page failed in the browser (above)")
endif()
