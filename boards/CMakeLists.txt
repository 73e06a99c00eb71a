# boards/: the simulator, QEMU and real-MCU boards (issue 5). Nothing is built here yet.
