# common C library (loop step, wire protocol): added with the firmware work
