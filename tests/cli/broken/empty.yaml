# Breaks: the file holds nothing but comments (an empty document).
