# Turn a text file into a C string constant: -DIN=file -DOUT=file.c -DSYMBOL=name
file(READ "${IN}" hex HEX)
string(REGEX REPLACE "([0-9a-f][0-9a-f])" "0x\\1," bytes "${hex}")
file(WRITE "${OUT}" "/* Generated from ${IN} by cmake/embed.cmake. */\n"
     "const char ${SYMBOL}[] = {${bytes} 0x00};\n")
