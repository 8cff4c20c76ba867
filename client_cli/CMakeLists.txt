# The thin client arrives with the network server (issue 4); it will know only protocol/.
