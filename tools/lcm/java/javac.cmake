# javac of every .java file lcm-gen wrote under SOURCES, into CLASSES (a script, because
# the file names are known only after lcm-gen ran).
file(GLOB_RECURSE sources ${SOURCES}/*.java)
if(NOT sources)
  message(FATAL_ERROR "lcm-gen wrote no .java files into ${SOURCES}")
endif()
execute_process(COMMAND ${JAVAC} -nowarn -encoding UTF-8 --release 11 -cp ${CLASSPATH} -d ${CLASSES} ${sources}
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "javac failed (${rc})")
endif()
